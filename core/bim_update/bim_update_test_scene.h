// A small design (a pipe run with a reducer, a horizontal elbow, a tee with
// a branch, a vertical elbow; a duct run with an elbow) and the scan a
// perfect extractor would give of its as-built variant: every system
// shifted rigidly, pipe ends seen short of the fittings (as occlusion and
// classification leave them), some fittings not seen at all, one extra
// pipe. The truth is the shifted design. Shared by the matching and
// correction tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "core/bim/as_built_model.h"
#include "core/bim/design_model.h"

namespace asbuilt::bim::testing {

struct TestScene {
  DesignModel design;
  DesignModel truth;          // the design shifted as built (same components, same order)
  AsBuiltModel scan;
  std::vector<int> design_of_segment;  // truth: per scan segment, the design index or -1
  std::vector<int> design_of_fitting;  // truth: per scan fitting
};

inline DesignComponent MakeSegment(std::string guid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   double radius) {
  DesignComponent c;
  c.guid = std::move(guid);
  c.kind = DesignKind::kPipeSegment;
  c.section.shape = SectionShape::kRound;
  c.section.radius = radius;
  c.start = a;
  c.end = b;
  return c;
}

inline DesignComponent MakeDuct(std::string guid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                double width, double height) {
  DesignComponent c = MakeSegment(std::move(guid), a, b, 0.0);
  c.kind = DesignKind::kDuctSegment;
  c.section = DesignSection{SectionShape::kRectangular, 0.0, width, height};
  return c;
}

inline DesignComponent MakeFitting(std::string guid, DesignKind kind, FittingKind fitting,
                                   const Eigen::Vector3d& centre, double radius) {
  DesignComponent c = MakeSegment(std::move(guid), centre, centre, radius);
  c.kind = kind;
  c.fitting = fitting;
  return c;
}

// origin: where the design lies (georeferenced when large).
inline TestScene MakeTestScene(const Eigen::Vector3d& origin, uint32_t seed, bool with_extra = true) {
  using V = Eigen::Vector3d;
  const double r4 = 0.05715, r3 = 0.04445;  // NPS 4 and NPS 3 outside radii
  const double a = 0.1524;                  // NPS 4 long-radius elbow centre-to-end
  const double c_tee = 0.1048;              // NPS 4 tee centre-to-end
  const double h = 0.051;                   // half of a 4 x 3 reducer's length
  const double ad = 0.30;                   // duct elbow centre-to-end
  const V o = origin;
  DesignModel d;
  d.schema = "IFC4";
  auto& c = d.components;
  c.push_back(MakeSegment("S4", o + V(-3, 0, 3), o + V(-h, 0, 3), r3));                                  // 0
  c.push_back(MakeFitting("R", DesignKind::kPipeFitting, FittingKind::kReducer, o + V(0, 0, 3), r4));  // 1
  c.push_back(MakeSegment("S0", o + V(h, 0, 3), o + V(5 - a, 0, 3), r4));                               // 2
  c.push_back(MakeFitting("E1", DesignKind::kPipeFitting, FittingKind::kElbow, o + V(5, 0, 3), r4));   // 3
  c.push_back(MakeSegment("S1", o + V(5, a, 3), o + V(5, 2 - c_tee, 3), r4));                           // 4
  c.push_back(MakeFitting("T", DesignKind::kPipeFitting, FittingKind::kTee, o + V(5, 2, 3), r4));      // 5
  c.push_back(MakeSegment("S2", o + V(5, 2 + c_tee, 3), o + V(5, 5 - a, 3), r4));                       // 6
  c.push_back(MakeSegment("S3", o + V(5 + c_tee, 2, 3), o + V(8, 2, 3), r4));                           // 7
  c.push_back(MakeFitting("E2", DesignKind::kPipeFitting, FittingKind::kElbow, o + V(5, 5, 3), r4));   // 8
  c.push_back(MakeSegment("S5", o + V(5, 5, 3 - a), o + V(5, 5, 1), r4));                               // 9
  c.push_back(MakeDuct("D0", o + V(0, 3, 3.3), o + V(3 - ad, 3, 3.3), 0.4, 0.3));                       // 10
  c.push_back(MakeFitting("DE", DesignKind::kDuctFitting, FittingKind::kElbow, o + V(3, 3, 3.3), 0.0)); // 11
  c.push_back(MakeDuct("D1", o + V(3, 3 + ad, 3.3), o + V(3, 7, 3.3), 0.4, 0.3));                       // 12
  c[11].section = DesignSection{SectionShape::kRectangular, 0.0, 0.4, 0.3};
  for (auto [x, y] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {5, 7},
                                                      {6, 8}, {8, 9}, {10, 11}, {11, 12}})
    d.connections.push_back({x, y, ConnectionSource::kPorts, 0});

  TestScene scene;
  scene.design = d;
  scene.truth = d;
  const V pipe_shift(0.03, -0.05, 0.02), duct_shift(0.0, 0.08, -0.04);
  for (size_t i = 0; i < c.size(); ++i) {
    const V s = i >= 10 ? duct_shift : pipe_shift;
    scene.truth.components[i].start += s;
    scene.truth.components[i].end += s;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> cut(0.02, 0.10);
  std::normal_distribution<double> noise(0.0, 0.0007);
  auto jitter = [&] { return V(noise(rng), noise(rng), noise(rng)); };
  scene.design_of_segment.clear();
  for (size_t i = 0; i < c.size(); ++i) {
    const DesignComponent& t = scene.truth.components[i];
    if (t.kind != DesignKind::kPipeSegment && t.kind != DesignKind::kDuctSegment) continue;
    const V u = (t.end - t.start).normalized();
    // Which ends meet a fitting (cut short there), from the connections.
    bool at_start = false, at_end = false;
    for (const DesignConnection& k : d.connections) {
      const int other = k.a == static_cast<int>(i) ? k.b : (k.b == static_cast<int>(i) ? k.a : -1);
      if (other < 0) continue;
      const V centre = scene.truth.components[static_cast<size_t>(other)].start;
      ((centre - t.start).norm() < (centre - t.end).norm() ? at_start : at_end) = true;
    }
    AsBuiltSegment s;
    s.kind = t.kind;
    s.section = t.section;
    if (t.kind == DesignKind::kDuctSegment) s.width_axis = V(0, 0, 1).cross(u).normalized();
    s.start = t.start + u * (at_start ? cut(rng) : 0.0) + jitter();
    s.end = t.end - u * (at_end ? cut(rng) : 0.0) + jitter();
    // Scans are oriented either way.
    if (i % 3 == 1) std::swap(s.start, s.end);
    s.rms = 0.002;
    s.inliers = 5000;
    s.confidence = 0.9;
    scene.scan.segments.push_back(s);
    scene.design_of_segment.push_back(static_cast<int>(i));
  }
  // Seen fittings: the horizontal elbow and the tee (centres from their
  // points, a centimetre off) and the reducer (a cone's extent: a few
  // millimetres); the vertical elbow and the duct elbow are hidden.
  auto scan_index = [&](int design_index) {
    for (size_t k = 0; k < scene.design_of_segment.size(); ++k)
      if (scene.design_of_segment[k] == design_index) return static_cast<int>(k);
    return -1;
  };
  AsBuiltFitting e1;
  e1.kind = FittingKind::kElbow;
  e1.centre = scene.truth.components[3].start + V(-0.01, 0.01, 0.0);
  e1.segments = {scan_index(2), scan_index(4)};
  e1.points = 800;
  e1.confidence = 0.8;
  AsBuiltFitting tee = e1;
  tee.kind = FittingKind::kTee;
  tee.centre = scene.truth.components[5].start + V(0.01, 0.0, -0.005);
  tee.segments = {scan_index(4), scan_index(6), scan_index(7)};
  AsBuiltFitting reducer = e1;
  reducer.kind = FittingKind::kReducer;
  reducer.centre = scene.truth.components[1].start + V(0.003, 0.004, 0.0);
  reducer.segments = {scan_index(0), scan_index(2)};
  scene.scan.fittings = {e1, tee, reducer};
  scene.design_of_fitting = {3, 5, 1};
  if (with_extra) {
    AsBuiltSegment extra = scene.scan.segments[0];
    extra.start = o + V(10, 10, 3);
    extra.end = o + V(12, 10, 3);
    scene.scan.segments.push_back(extra);
    scene.design_of_segment.push_back(-1);
  }
  return scene;
}

}  // namespace asbuilt::bim::testing
