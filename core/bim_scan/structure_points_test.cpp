#include "core/bim_scan/structure_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace asbuilt::bim_scan {
namespace {

using Eigen::Vector3d;

TEST(StructurePoints, BoxSignedDistance) {
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d c(1, 2, 3), h(0.5, 0.2, 1.0);
  EXPECT_NEAR(BoxSignedDistance(c, c, axes, h), -0.2, 1e-12);                       // centre: nearest face 0.2 away
  EXPECT_NEAR(BoxSignedDistance(c + axes.col(0) * 0.8, c, axes, h), 0.3, 1e-12);    // outside a face
  EXPECT_NEAR(BoxSignedDistance(c + axes * Vector3d(0.8, 0.6, 0), c, axes, h), 0.5, 1e-12);  // outside an edge
}

// A wall face scanned with 3 mm noise, a pipe 6 cm in front of it: the
// band (|median| + 4 sigma, measured) takes the wall's points, not the pipe's.
TEST(StructurePoints, TheBandFollowsTheMeasuredNoiseOfTheFace) {
  const Vector3d origin(500000.0, 4000000.0, 100.0);
  bim::StructuralElement wall;
  wall.centre = origin + Vector3d(0, 0.1, 1.5);
  wall.half_extents = Vector3d(5, 0.1, 1.5);
  PointCloud cloud(origin);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.003);
  size_t wall_points = 0;
  for (int i = 0; i < 100; ++i) {
    for (int k = 0; k < 30; ++k) {
      cloud.positions().emplace_back(-2.0f + 0.04f * i, static_cast<float>(noise(rng)), 0.1f * k);
      ++wall_points;
    }
  }
  for (int i = 0; i < 200; ++i) cloud.positions().emplace_back(-2.0f + 0.02f * i, -0.06f, 1.0f);  // the pipe
  cloud.positions().emplace_back(std::nanf(""), 0.0f, 0.0f);
  auto s = MarkStructurePoints(cloud, {wall});
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  ASSERT_EQ(s->band_m.size(), 1u);
  EXPECT_NEAR(s->band_m[0], 4 * 0.003, 0.004);
  size_t marked_wall = 0;
  for (size_t i = 0; i < wall_points; ++i) marked_wall += s->on_structure[i];
  EXPECT_GE(marked_wall, wall_points * 99 / 100);
  for (size_t i = wall_points; i < cloud.size(); ++i) EXPECT_EQ(s->on_structure[i], 0) << i;
  EXPECT_EQ(s->points, marked_wall);
}

TEST(StructurePoints, CancelledWhenAsked) {
  PointCloud cloud;
  cloud.positions().emplace_back(0.0f, 0.0f, 0.0f);
  bim::StructuralElement e;
  e.half_extents = Vector3d::Constant(1.0);
  Progress cancel([](std::string_view, double) { return false; });
  auto s = MarkStructurePoints(cloud, {e}, cancel);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::bim_scan
