// Generated components with truth for the measurement tests (test-only,
// header-only): the paper-like bent cap sampled as a UAV cloud, and the
// matching of measured planes to truth faces.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <optional>

#include "core/measurement/measurement_tree.h"
#include "core/synth/bent_cap_scene.h"
#include "core/synth/precast_truth_edges.h"
#include "core/synth/uav_sampler.h"

namespace asbuilt::measurement_testing {

struct SampledCap {
  synth::SceneTruth truth;
  PointCloud cloud;
  const synth::ObjectTruth* cap = nullptr;
  synth::VisibleTopology visible;
};

// 5 mm isotropic noise, bottom unseen (it rests on the ground), rebar holes.
inline SampledCap SampleBentCap(const synth::BentCapSceneOptions& options, double density, uint64_t seed) {
  auto scene = synth::BuildBentCapScene(options, seed);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  synth::UavOptions uav;
  uav.density_per_m2 = density;
  uav.noise_sigma_m = 0.005;
  uav.colors = false;
  uav.part_ids = true;
  auto scan = synth::SampleUav(*scene, uav, seed);
  EXPECT_TRUE(scan.ok()) << scan.error().ToString();
  SampledCap s;
  s.truth = synth::TruthFor(*scene, *scan);
  s.cloud = std::move(scan->cloud);
  s.cap = s.truth.Object(1);
  s.visible = synth::VisibleTopologyOf(*s.cap, synth::FacePointCounts(s.cloud, 1), 500);
  return s;
}

// Truth face of a measured plane: outward normals within 3 degrees and the
// face's centre within 3 cm of the plane, the nearest of those (compared in the tree's local
// frame: a global d would lose the millimetres to the origin's size).
inline std::optional<int> TruthFace(const synth::ObjectTruth& object, const MeasurementTree& tree, int plane) {
  const PlaneFit& p = tree.planes()[static_cast<size_t>(plane)].plane;
  // Of coplanar faces (the two ledge tops) the one whose centre is nearest.
  std::optional<int> best;
  double best_distance = 0.0;
  for (const auto& f : object.faces) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : f.vertices) centre += (v - tree.origin()) / static_cast<double>(f.vertices.size());
    if (f.normal.dot(p.normal) < std::cos(3.0 * M_PI / 180.0) || std::abs(p.Distance(centre)) > 0.03) continue;
    const double distance = (centre - p.centroid).norm();
    if (!best || distance < best_distance) {
      best = f.id;
      best_distance = distance;
    }
  }
  return best;
}

inline std::map<int, int> FaceOfPlane(const synth::ObjectTruth& object, const MeasurementTree& tree) {
  std::map<int, int> out;
  for (const auto& p : tree.planes()) {
    if (auto f = TruthFace(object, tree, p.id)) out[p.id] = *f;
  }
  return out;
}

}  // namespace asbuilt::measurement_testing
