// Test-only: generated pipe racks scanned by the TLS simulator (2 mm range
// noise, 10 % outliers, clutter, columns in front), with their truth, a
// k-d tree, the measured scale and, like the fit_pipes job's preparation,
// PCA normals with curvature and coarse regions. Built once per seed per
// test binary (the scan is the slow part).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "core/fitting/cylinder.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/surface_preparation.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/scan_result.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt::fitting_testing {

// Statistics of error lists (NaN when empty, so an empty list fails a bound).
inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}
inline double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

struct ScannedRackScene {
  PointCloud cloud;  // local float positions + double origin at 500000, 4000000, 100
  synth::SceneTruth truth;
  Eigen::Vector3d station = Eigen::Vector3d::Zero();  // first scanner station, local
  std::unique_ptr<KdTree> tree;
  CloudScale scale;
  std::vector<int32_t> regions;  // per point, -1 = none (PrepareSurfaces defaults)

  // The pipe's truth cylinder in local coordinates.
  Cylinder Local(const synth::CylinderTruth& c) const { return {c.axis_point - cloud.origin(), c.direction, c.radius}; }

  // Where a user clicks at `fraction` of the pipe's length: its own point
  // nearest to the first station within 2 cm of that cross-section.
  std::optional<Eigen::Vector3d> ClickOn(const synth::ObjectTruth& object, double fraction) const {
    const Cylinder axis = Local(*object.cylinder);
    std::optional<Eigen::Vector3d> click;
    double best = 1e300;
    for (uint32_t i = 0; i < cloud.size(); ++i) {
      if (cloud.object_ids()[i] != object.id) continue;
      const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
      if (std::abs(AxisParameter(axis, p) - fraction * object.cylinder->length) > 0.02) continue;
      const double d = (p - station).squaredNorm();
      if (d < best) best = d, click = p;
    }
    return click;
  }
};

inline const ScannedRackScene& ScannedRack(uint64_t seed) {
  static std::map<uint64_t, std::unique_ptr<ScannedRackScene>> cache;
  auto& slot = cache[seed];
  if (slot) return *slot;
  slot = std::make_unique<ScannedRackScene>();
  synth::PipeRackOptions rack;
  rack.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  rack.pipes = 6;
  rack.levels = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  if (!scene.ok()) return *slot;
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  // Only the half space towards the rack, at 0.1 deg: the rays of a full
  // 0.2 deg sweep, four times the density on the pipes.
  tls.horizontal_min_deg = 0.0;
  tls.horizontal_max_deg = 180.0;
  tls.vertical_min_deg = -15.0;
  tls.vertical_max_deg = 60.0;
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.1;
  tls.range_noise_sigma_m = 0.002;
  tls.outlier_fraction = 0.10;
  auto scan = synth::ScanTls(*scene, tls, seed + 100);
  if (!scan.ok()) return *slot;
  slot->truth = synth::TruthFor(*scene, *scan);
  slot->station = tls.stations.front();
  slot->cloud = std::move(scan->cloud);
  slot->tree = std::make_unique<KdTree>(slot->cloud.positions());
  slot->scale = EstimateCloudScale(slot->cloud, *slot->tree).value();
  SurfacePreparationOptions surfaces;  // as the fit_pipes job prepares (FittingPreparationOptions)
  surfaces.regions.k = 30;
  surfaces.regions.smoothness_deg = 3.0;
  auto prepared = PrepareSurfaces(slot->cloud, *slot->tree, surfaces);
  if (prepared.ok()) slot->regions = std::move(prepared->regions.labels);
  return *slot;
}

}  // namespace asbuilt::fitting_testing
