// Generated components with truth for the measurement tests (test-only,
// header-only): the paper-like bent cap sampled as a UAV cloud, and the
// matching of measured planes to truth faces.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <random>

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

namespace asbuilt::measurement_testing {

// Points on the faces of an axis-aligned box [0, size] (faces in the order
// -x, +x, -y, +y, -z, +z; those with keep[f] false are left out), on a
// jittered grid of the given spacing, isotropic Gaussian noise.
inline PointCloud SampleBox(const Eigen::Vector3d& size, const std::array<bool, 6>& keep, double spacing, double noise,
                            uint32_t seed, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  PointCloud cloud(origin);
  for (int f = 0; f < 6; ++f) {
    if (!keep[static_cast<size_t>(f)]) continue;
    const int axis = f / 2;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (double a = 0.5 * spacing; a < size[u]; a += spacing) {
      for (double b = 0.5 * spacing; b < size[v]; b += spacing) {
        Eigen::Vector3d p;
        p[axis] = (f % 2) * size[axis];
        p[u] = std::clamp(a + jitter(rng) * spacing, 0.0, size[u]);
        p[v] = std::clamp(b + jitter(rng) * spacing, 0.0, size[v]);
        cloud.positions().push_back(
            (p + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng))).cast<float>());
      }
    }
  }
  return cloud;
}

}  // namespace asbuilt::measurement_testing
