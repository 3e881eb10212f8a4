// The degenerate inputs: each gives a clear, specific error or a
// partial tree marked as such, never a crash or invented corners.
#include <gtest/gtest.h>

#include "core/measurement/component_measurement.h"
#include "core/measurement/measurement_test_scenes.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using measurement_testing::SampleBox;

constexpr double kSpacing = 0.02;
constexpr double kNoise = 0.002;

TEST(DegenerateComponents, ClosedBoxHasTwelveEdgesAndEightCorners) {
  const Vector3d size(2.0, 1.0, 0.6);
  auto m = MeasureComponentCloud(SampleBox(size, {true, true, true, true, true, true}, kSpacing, kNoise, 1), std::nullopt, {});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->tree.planes().size(), 6u);
  EXPECT_EQ(m->tree.lines().size(), 12u);
  EXPECT_EQ(m->tree.corners().size(), 8u);
  ASSERT_EQ(m->tree.edges().size(), 12u);
  EXPECT_FALSE(m->tree.partial());
  for (const auto& e : m->tree.edges()) {
    EXPECT_FALSE(e.open());
    const double truth = std::abs(e.end[0] - e.start[0]) > 0.5 * size[0]   ? size[0]
                         : std::abs(e.end[1] - e.start[1]) > 0.5 * size[1] ? size[1]
                                                                           : size[2];
    EXPECT_NEAR(e.length(), truth, 0.002) << ToString(e.line);
    EXPECT_FALSE(m->tree.FindLine(e.line)->reentrant);
    EXPECT_NEAR(m->tree.FindLine(e.line)->interior_angle_deg, 90.0, 0.5);
  }
  // Three face distances (opposite pairs): the box's size.
  int opposite = 0;
  for (const auto& d : m->dimensions) {
    if (d.kind != DimensionKind::kFaceDistance || d.overall) continue;
    EXPECT_TRUE(d.opposite);
    const bool is_size = std::abs(d.value - size[0]) < 0.003 || std::abs(d.value - size[1]) < 0.003 ||
                         std::abs(d.value - size[2]) < 0.003;
    EXPECT_TRUE(is_size) << d.name << " " << d.value;
    ++opposite;
  }
  EXPECT_EQ(opposite, 3);
}

TEST(DegenerateComponents, BoxWithAMissingFaceIsAPartialTreeWithoutInventedCorners) {
  // No bottom (-z): its 4 edges and 4 corners cannot be measured.
  auto m = MeasureComponentCloud(SampleBox({2.0, 1.0, 0.6}, {true, true, true, true, false, true}, kSpacing, kNoise, 2),
                                 std::nullopt, {});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->tree.planes().size(), 5u);
  EXPECT_EQ(m->tree.lines().size(), 8u);
  EXPECT_EQ(m->tree.corners().size(), 4u);
  size_t open = 0;
  for (const auto& e : m->tree.edges()) {
    if (!e.open()) continue;
    ++open;
    // The 4 vertical edges, bounded by where the side points end (z = 0).
    EXPECT_NEAR(e.length(), 0.6, 0.05) << ToString(e.line);
  }
  EXPECT_EQ(open, 4u);
  ASSERT_TRUE(m->tree.partial());
  EXPECT_NE(m->tree.partial_reasons()[0].find("open"), std::string::npos);
  for (const auto& d : m->dimensions) {
    if (d.kind == DimensionKind::kEdgeLength && d.open) {
      EXPECT_TRUE(d.line.has_value());
    }
  }
}

TEST(DegenerateComponents, TwoParallelPlanesGiveAFaceDistanceAndAPartialTree) {
  // Two 2 m x 1 m walls 0.3 m apart, nothing between them.
  PointCloud cloud = SampleBox({2.0, 1.0, 0.3}, {false, false, false, false, true, true}, kSpacing, kNoise, 3);
  auto m = MeasureComponentCloud(std::move(cloud), std::nullopt, {});
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->tree.planes().size(), 2u);
  EXPECT_TRUE(m->tree.lines().empty());
  EXPECT_TRUE(m->tree.corners().empty());
  ASSERT_TRUE(m->tree.partial());
  EXPECT_NE(m->tree.partial_reasons()[0].find("no two planes are adjacent"), std::string::npos);
  ASSERT_EQ(m->dimensions.size(), 1u);
  EXPECT_EQ(m->dimensions[0].kind, DimensionKind::kFaceDistance);
  EXPECT_NEAR(m->dimensions[0].value, 0.3, 0.002);
}

TEST(DegenerateComponents, ASinglePlaneIsADegenerateError) {
  auto m = MeasureComponentCloud(SampleBox({2.0, 1.0, 0.3}, {false, false, false, false, false, true}, kSpacing, kNoise, 4),
                                 std::nullopt, {});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(m.error().message.find("only one plane"), std::string::npos) << m.error().message;
}

TEST(DegenerateComponents, EmptyTinyAndNonFiniteExtractionsAreTypedErrors) {
  auto empty = MeasureComponentCloud(PointCloud(), std::nullopt, {});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(empty.error().message.find("no points"), std::string::npos);
  PointCloud few;
  for (int i = 0; i < 5; ++i) few.positions().emplace_back(0.1f * i, 0.0f, 0.0f);
  auto tiny = MeasureComponentCloud(few, std::nullopt, {});
  ASSERT_FALSE(tiny.ok());
  EXPECT_EQ(tiny.error().code, ErrorCode::kDegenerate);
  few.positions().emplace_back(NAN, 0.0f, 0.0f);
  EXPECT_EQ(MeasureComponentCloud(few, std::nullopt, {}).error().code, ErrorCode::kInvalidData);
  // Scatter with no plane at all.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PointCloud scatter;
  for (int i = 0; i < 3000; ++i) scatter.positions().emplace_back(u(rng), u(rng), u(rng));
  auto none = MeasureComponentCloud(scatter, std::nullopt, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(none.error().message.find("no plane"), std::string::npos) << none.error().message;
}

TEST(DegenerateComponents, AbsurdOptionsNameTheField) {
  const PointCloud box = SampleBox({1.0, 1.0, 1.0}, {true, true, true, true, true, true}, 0.05, kNoise, 6);
  MeasureOptions bad;
  bad.parallel_tolerance_deg = 90.0;
  auto a = MeasureComponentCloud(box, std::nullopt, bad);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("parallel_tolerance_deg"), std::string::npos);
  bad = {};
  bad.planes.coplanar_angle_deg = 0.0;
  auto b = MeasureComponentCloud(box, std::nullopt, bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("coplanar_angle_deg"), std::string::npos);
  bad = {};
  bad.planes.regions.k = 1;
  EXPECT_EQ(MeasureComponentCloud(box, std::nullopt, bad).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt
