// How a per-point neighbourhood is chosen. A fixed k fails when density and
// noise vary (at 9 mm spacing and 5 mm noise, k = 30 normals left 16 % of a
// beam unsegmented in PCL), so the default derives a radius from the
// measured spacing and noise.
#pragma once

#include "core/geometry/cloud_statistics.h"

namespace asbuilt {

struct NeighborhoodOptions {
  enum class Mode {
    kAuto,    // radius from CloudScale (see AutoRadius), capped at max_neighbors
    kKnn,     // the k nearest
    kRadius,  // all within `radius`, capped at max_neighbors nearest
  };
  Mode mode = Mode::kAuto;
  int k = 30;
  double radius = 0.0;       // m, for kRadius
  int max_neighbors = 200;   // cap for kAuto/kRadius (keeps cost bounded in dense spots)
  int min_neighbors = 6;     // fewer => no normal for that point (NaN, counted)
  // kAuto only: where the radius holds fewer than this many points (sparse
  // parts of a scan: far from the station, grazing angles), the neighbourhood
  // grows to this many nearest points instead of leaving the point without a
  // normal. 0 disables the fallback.
  int sparse_fallback_k = 12;
  // kAuto only: each point's radius also follows its local density (16
  // nearest), never dropping below the cloud-wide radius. Scans are dense
  // near the station and sparse far away; one radius fits neither end.
  bool adapt_to_local_density = true;
  // Target angular standard error of a PCA normal for kAuto, in degrees.
  double target_normal_error_deg = 1.0;
};

// Radius r such that a PCA normal over a disk of radius r at the given
// spacing s and noise sigma has angular std. error ~ target: with
// N = pi r^2 / s^2 points, err ~ 2 sigma / (sqrt(N) r)  =>
// r = sqrt(2 sigma s / (sqrt(pi) err)); never below 3 s (~28 neighbours).
double AutoRadius(const CloudScale& scale, double target_normal_error_deg);

// Validates options (names the bad field) before a long run.
Status ValidateNeighborhood(const NeighborhoodOptions& options);

}  // namespace asbuilt
