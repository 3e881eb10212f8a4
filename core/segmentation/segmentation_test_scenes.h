// Scanned synthetic scenes with per-point truth for the segmentation tests
// (test-only, header-only), and the measures the tests assert on.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "core/synth/pipe_rack_scene.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/scene.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt::segmentation_testing {

struct ScannedScene {
  synth::Scene scene;
  PointCloud cloud;  // labels and object_ids from the generator
};

inline ScannedScene ScanScene(synth::Scene scene, double step_deg, uint64_t seed) {
  synth::TlsOptions tls;
  tls.stations = scene.default_stations();
  tls.horizontal_step_deg = tls.vertical_step_deg = step_deg;
  auto scan = synth::ScanTls(scene, tls, seed);
  EXPECT_TRUE(scan.ok()) << scan.error().ToString();
  PointCloud cloud = scan.ok() ? std::move(scan->cloud) : PointCloud();
  return {std::move(scene), std::move(cloud)};
}

// A 6 m rack with a back and a side wall, 5 pipes, clutter.
inline ScannedScene ScanRack(double step_deg, uint64_t seed, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  synth::PipeRackOptions rack;
  rack.origin = origin;
  rack.length_m = 6.0;
  rack.walls = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  return ScanScene(std::move(*scene), step_deg, seed);
}

inline ScannedScene ScanPrecastYard(double step_deg, uint64_t seed) {
  auto scene = synth::BuildPrecastYard({}, seed);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  return ScanScene(std::move(*scene), step_deg, seed);
}

// Points of the objects of one type.
inline std::vector<int32_t> ObjectsOfType(const synth::Scene& scene, synth::ObjectType type) {
  std::vector<int32_t> ids;
  for (const auto& o : scene.objects()) {
    if (o.truth.type == type) ids.push_back(o.truth.id);
  }
  return ids;
}

inline std::vector<uint32_t> PointsOfObject(const PointCloud& cloud, int32_t id) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.object_ids()[i] == id) out.push_back(static_cast<uint32_t>(i));
  }
  return out;
}

struct BestMatch {
  int32_t label = -1;   // the region overlapping the truth set most
  double iou = 0.0;     // |region ∩ truth| / |region ∪ truth|
  size_t overlap = 0;
};

// The region (of per-point labels) with the largest intersection with
// `truth`, and its IoU.
inline BestMatch BestRegion(const std::vector<int32_t>& labels, const std::vector<std::vector<uint32_t>>& regions,
                            const std::vector<uint32_t>& truth) {
  std::map<int32_t, size_t> overlap;
  for (const uint32_t i : truth) {
    if (labels[i] >= 0) ++overlap[labels[i]];
  }
  BestMatch best;
  for (const auto& [label, count] : overlap) {
    if (count > best.overlap) best = {label, 0.0, count};
  }
  if (best.label >= 0) {
    const size_t uni = truth.size() + regions[static_cast<size_t>(best.label)].size() - best.overlap;
    best.iou = static_cast<double>(best.overlap) / static_cast<double>(uni);
  }
  return best;
}

}  // namespace asbuilt::segmentation_testing
