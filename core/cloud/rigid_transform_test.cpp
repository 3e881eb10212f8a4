#include "core/cloud/rigid_transform.h"

#include <gtest/gtest.h>

namespace asbuilt {
namespace {

TEST(RigidTransform, AGeoreferencedCloudMovedByAYawAndAShiftKeepsItsMillimetres) {
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  PointCloud cloud(origin);
  for (int i = 0; i < 100; ++i) cloud.positions().emplace_back(0.37f * i, -12.5f + 0.21f * i, 3.0f);
  cloud.normals().assign(cloud.size(), Eigen::Vector3f::UnitX());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(3.2, -1.7, 0.4) - t.linear() * origin + origin;  // about the origin
  std::vector<Eigen::Vector3d> expected;
  for (size_t i = 0; i < cloud.size(); ++i) expected.push_back(t * cloud.GlobalPosition(i));
  TransformCloud(cloud, t);
  for (size_t i = 0; i < cloud.size(); ++i) EXPECT_LT((cloud.GlobalPosition(i) - expected[i]).norm(), 5e-6) << i;
  EXPECT_NEAR(cloud.normals()[0].x(), std::cos(0.12), 1e-6);
  EXPECT_NEAR(cloud.normals()[0].y(), std::sin(0.12), 1e-6);
  // The inverse brings it back.
  TransformCloud(cloud, t.inverse());
  EXPECT_LT((cloud.GlobalPosition(7) - (origin + Eigen::Vector3d(0.37f * 7, -12.5f + 0.21f * 7, 3.0))).norm(), 1e-5);
}

}  // namespace
}  // namespace asbuilt
