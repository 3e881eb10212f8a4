#include "core/synth/pipe_rack_scene.h"

#include <gtest/gtest.h>

#include <map>

#include "core/synth/pipe_router.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

std::map<ObjectType, int> CountTypes(const Scene& scene) {
  std::map<ObjectType, int> counts;
  for (const auto& o : scene.objects()) ++counts[o.truth.type];
  return counts;
}

TEST(PipeRackScene, DefaultHasEveryComponent) {
  auto scene = BuildPipeRack({}, 1);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  auto counts = CountTypes(*scene);
  EXPECT_EQ(counts[ObjectType::kFloor], 1);
  EXPECT_EQ(counts[ObjectType::kWall], 1);
  EXPECT_EQ(counts[ObjectType::kColumn], 3);  // 12 m in 6 m bays, one column line (wall-anchored beams)
  EXPECT_GE(counts[ObjectType::kBeam], 3 + 1);
  EXPECT_GE(counts[ObjectType::kPipe], 5);
  EXPECT_EQ(counts[ObjectType::kElbow], 3);  // drop (2) and riser (1)
  EXPECT_EQ(counts[ObjectType::kTee], 1);
  EXPECT_EQ(counts[ObjectType::kReducer], 1);
  EXPECT_EQ(counts[ObjectType::kFlange], 2);
  EXPECT_GE(counts[ObjectType::kSupport], 1);
  EXPECT_EQ(scene->default_stations().size(), 2u);

  PipeRackOptions two;
  two.levels = 2;
  two.walls = 2;
  two.pipes = 7;
  auto big = BuildPipeRack(two, 1);
  ASSERT_TRUE(big.ok()) << big.error().ToString();
  counts = CountTypes(*big);
  EXPECT_EQ(counts[ObjectType::kWall], 2);
  EXPECT_GE(counts[ObjectType::kPipe], 7 + 3);
}

TEST(PipeRackScene, DiametersComeFromTheCatalogAndElbowsAreLongRadius) {
  auto scene = BuildPipeRack({}, 2);
  ASSERT_TRUE(scene.ok());
  const auto& catalog = catalog::DefaultPipeCatalog();
  int checked = 0;
  for (const auto& o : scene->objects()) {
    const ObjectTruth& t = o.truth;
    if (t.cylinder && t.type == ObjectType::kPipe) {
      const auto* size = catalog.FindNominal(t.cylinder->nominal, t.cylinder->standard);
      ASSERT_NE(size, nullptr) << t.name;
      EXPECT_DOUBLE_EQ(2 * t.cylinder->radius, size->outside_diameter_m) << t.name;
      ++checked;
    }
    if (t.elbow) {
      const auto* size = catalog.FindNominal(t.elbow->nominal, t.elbow->standard);
      ASSERT_NE(size, nullptr);
      EXPECT_DOUBLE_EQ(t.elbow->bend_radius, std::max(1.5 * size->nominal_size_m, size->outside_diameter_m));
      EXPECT_NEAR(t.elbow->angle_rad, std::numbers::pi / 2, 1e-12);
    }
    if (t.reducer) {
      EXPECT_GT(t.reducer->radius_start, t.reducer->radius_end);
      EXPECT_DOUBLE_EQ(2 * t.reducer->radius_end,
                       catalog.FindNominal(t.reducer->nominal_end, t.reducer->standard)->outside_diameter_m);
    }
  }
  EXPECT_GE(checked, 5);
}

TEST(PipeRackScene, PipesRunCloseToEachOtherAndToTheWall) {
  PipeRackOptions options;
  options.min_gap_m = 0.02;
  options.max_gap_m = 0.06;
  options.wall_gap_m = 0.04;
  auto scene = BuildPipeRack(options, 5);
  ASSERT_TRUE(scene.ok());
  // The first straight piece of each first-level line, by y from the wall.
  std::vector<CylinderTruth> runs;
  for (const auto& o : scene->objects()) {
    const auto& c = o.truth.cylinder;
    if (c && o.truth.type == ObjectType::kPipe && std::abs(c->axis_point.x() + 1.0) < 1e-9) runs.push_back(*c);
  }
  ASSERT_EQ(runs.size(), 5u);
  std::sort(runs.begin(), runs.end(), [](auto& a, auto& b) { return a.axis_point.y() > b.axis_point.y(); });
  const double wall_face = 2.0;
  EXPECT_NEAR(wall_face - (runs[0].axis_point.y() + runs[0].radius), 0.04, 1e-9);
  for (size_t i = 1; i < runs.size(); ++i) {
    const double gap = runs[i - 1].axis_point.y() - runs[i - 1].radius - runs[i].axis_point.y() - runs[i].radius;
    EXPECT_GE(gap, 0.02 - 1e-9);
    EXPECT_LE(gap, 0.06 + 1e-9);
    // All rest on the same beam top.
    EXPECT_NEAR(runs[i].axis_point.z() - runs[i].radius, options.height_m, 1e-9);
  }
}

TEST(PipeRackScene, ConnectedPiecesMeetEndToEnd) {
  auto scene = BuildPipeRack({}, 4);
  ASSERT_TRUE(scene.ok());
  int elbows = 0;
  for (const auto& o : scene->objects()) {
    if (!o.truth.elbow) continue;
    ++elbows;
    const ElbowTruth& e = *o.truth.elbow;
    // Each end of the elbow is an end of a connected piece, with a matching direction.
    for (const Vector3d& end : {e.start_point, e.end_point}) {
      bool found = false;
      for (int32_t other : o.truth.connected_to) {
        const auto& c = scene->object(other).truth.cylinder;
        if (!c) continue;
        const Vector3d a = c->axis_point, b = c->axis_point + c->length * c->direction;
        found = found || (a - end).norm() < 1e-9 || (b - end).norm() < 1e-9;
      }
      EXPECT_TRUE(found) << o.truth.name;
    }
    EXPECT_NEAR((e.start_point - e.centre).norm(), e.bend_radius, 1e-9);
    EXPECT_NEAR((e.end_point - e.centre).norm(), e.bend_radius, 1e-9);
  }
  EXPECT_EQ(elbows, 3);
}

TEST(PipeRackScene, SeedChangesTheLayoutDeterministically) {
  auto a = BuildPipeRack({}, 11), b = BuildPipeRack({}, 11), c = BuildPipeRack({}, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->objects().size(), b->objects().size());
  bool differs = a->objects().size() != c->objects().size();
  for (size_t i = 0; i < a->objects().size(); ++i) {
    EXPECT_EQ(a->objects()[i].truth.name, b->objects()[i].truth.name);
    EXPECT_EQ(a->objects()[i].truth.bounds.min, b->objects()[i].truth.bounds.min);
    if (i < c->objects().size()) differs = differs || a->objects()[i].truth.bounds.min != c->objects()[i].truth.bounds.min;
  }
  EXPECT_TRUE(differs);
}

TEST(PipeRackScene, EnStandardUsesDnSizes) {
  PipeRackOptions options;
  options.standard = "EN 10220";
  auto scene = BuildPipeRack(options, 1);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  for (const auto& o : scene->objects()) {
    if (o.truth.cylinder && o.truth.type == ObjectType::kPipe) {
      EXPECT_EQ(o.truth.cylinder->nominal.substr(0, 2), "DN");
    }
  }
}

TEST(PipeRackScene, RejectsAbsurdOptionsNamingThem) {
  auto expect_invalid = [](PipeRackOptions o, const std::string& name) {
    auto r = BuildPipeRack(o, 1);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  };
  PipeRackOptions o;
  o.origin = Vector3d(std::nan(""), 0, 0);
  expect_invalid(o, "origin");
  o = {};
  o.length_m = std::nan("");
  expect_invalid(o, "length_m");
  o = {};
  o.pipes = 0;
  expect_invalid(o, "pipes");
  o = {};
  o.min_gap_m = 0.1;
  o.max_gap_m = 0.05;
  expect_invalid(o, "gap");
  o = {};
  o.levels = 3;
  expect_invalid(o, "levels");
  o = {};
  o.standard = "ISO 0000";
  expect_invalid(o, "ISO 0000");
}

}  // namespace
}  // namespace asbuilt::synth
