// A terrestrial laser scanner: each station sweeps a grid of azimuth x
// elevation angles and ray-casts the scene, so only surfaces in its line of
// sight get points (the far side of a pipe, the back of a duct, the ground
// under a component stay empty).
//
// Per pulse: encoder jitter on the true beam direction (the point is
// reported along the nominal one), Gaussian range noise, dropout that grows
// with the incidence angle, intensity from reflectance and incidence, and,
// where the beam footprint straddles a depth discontinuity, a mixed pixel
// at the energy-weighted mean range (SynthClass::kMixedPixel, object -1).
// A small fraction of returns are replaced by random ghost points along the
// beam (SynthClass::kOutlier). Stations are merged into one cloud.
//
// Deterministic for a seed, independent of the thread count.
#pragma once

#include <vector>

#include "core/common/progress.h"
#include "core/synth/scan_result.h"

namespace asbuilt::synth {

class Scene;

struct TlsOptions {
  std::vector<Eigen::Vector3d> stations;  // scene local frame (metres from the scene origin)
  double horizontal_step_deg = 0.1;
  double vertical_step_deg = 0.1;
  double horizontal_min_deg = 0.0;  // azimuth from +x towards +y
  double horizontal_max_deg = 360.0;
  double vertical_min_deg = -60.0;  // elevation above the horizon
  double vertical_max_deg = 90.0;
  double min_range_m = 0.5;
  double max_range_m = 120.0;
  double range_noise_sigma_m = 0.002;
  double angular_jitter_sigma_rad = 2e-5;
  double beam_exit_diameter_m = 0.0035;
  double beam_divergence_rad = 0.0003;  // full angle
  bool mixed_pixels = true;
  double mixed_pixel_min_separation_m = 0.05;  // depth jump inside a footprint that mixes
  double outlier_fraction = 0.0005;
  double grazing_dropout_start_deg = 75.0;  // incidence where dropout starts...
  double grazing_dropout_full_deg = 88.0;   // ...and where every return is lost
  bool normals = false;      // true surface normals into cloud.normals()
  bool colors = false;       // material colours (as from the scanner's camera)
  bool part_ids = false;     // extra field kPartIdField
  bool station_ids = false;  // extra field kStationIdField
  int threads = 0;           // <= 0: all cores
  Progress progress;
};

// Errors (kInvalidArgument, naming the option): no stations, a non-finite
// station, steps <= 0 or absurdly fine (> 10^8 rays a station), empty or
// inverted angle ranges, ranges, noise or fractions out of bounds; an
// unfinalized scene is kInternal; cancellation kCancelled.
Result<ScanResult> ScanTls(const Scene& scene, const TlsOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
