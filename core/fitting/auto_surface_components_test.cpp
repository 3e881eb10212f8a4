#include "core/fitting/auto_surface_components.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <numeric>

namespace asbuilt {
namespace {

using Eigen::Vector3d;

TEST(AutoSurfaceComponents, PlaneKeepsTheLargestConnectedPatch) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 20; ++j) pts.emplace_back(0.01f * i, 0.01f * j, 0.0f);  // 1000 points
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.emplace_back(1.0f + 0.01f * i, 0.01f * j, 0.0f);  // 400, 0.5 m away
  std::vector<uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  const AutoPlane plane{Vector3d::UnitZ(), 0.0};
  auto big = LargestPlaneComponent(pts, all, plane, 0.03);
  ASSERT_EQ(big.size(), 1000u);
  EXPECT_EQ(big.front(), 0u);
  EXPECT_EQ(big.back(), 999u);
  // With cells larger than the gap both are one component.
  EXPECT_EQ(LargestPlaneComponent(pts, all, plane, 0.6).size(), pts.size());
  EXPECT_TRUE(LargestPlaneComponent(pts, {}, plane, 0.03).empty());
  EXPECT_TRUE(LargestPlaneComponent(pts, all, plane, 0.0).empty());
}

TEST(AutoSurfaceComponents, CylinderWrapsRoundAndSplitsAlongTheAxis) {
  const Cylinder c{Vector3d::Zero(), Vector3d::UnitZ(), 0.1};
  std::vector<Eigen::Vector3f> pts;
  // A full ring band 0..0.5 m whose samples straddle the atan2 seam, and a
  // second band 0.3 m further up.
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 60; ++j) {
      const double a = 2.0 * std::numbers::pi * j / 60.0 + 0.01;
      pts.emplace_back(0.1f * std::cos(a), 0.1f * std::sin(a), 0.01f * i);
    }
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 60; ++j) {
      const double a = 2.0 * std::numbers::pi * j / 60.0;
      pts.emplace_back(0.1f * std::cos(a), 0.1f * std::sin(a), 0.8f + 0.01f * i);
    }
  std::vector<uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  auto big = LargestCylinderComponent(pts, all, c, 0.03);
  EXPECT_EQ(big.size(), 3000u);
  // A half ring whose two ends meet only across the seam is still one piece.
  std::vector<uint32_t> seam;
  for (uint32_t k = 0; k < 3000; ++k) {
    const double a = std::atan2(pts[k].y(), pts[k].x());
    if (std::abs(a) > 2.0) seam.push_back(k);  // around +-pi
  }
  EXPECT_EQ(LargestCylinderComponent(pts, seam, c, 0.03).size(), seam.size());
}

}  // namespace
}  // namespace asbuilt
