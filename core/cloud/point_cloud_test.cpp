#include "core/cloud/point_cloud.h"

#include <gtest/gtest.h>

namespace asbuilt {
namespace {

TEST(PointCloud, GeoreferencedCoordinatesKeepMillimetres) {
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  PointCloud cloud(origin);
  // Offsets across the whole allowed local range.
  const std::vector<Eigen::Vector3d> pts = {
      origin + Eigen::Vector3d(0.0001, 0.0002, 0.0003),
      origin + Eigen::Vector3d(8191.9991, -8191.9993, 1234.5677),
      origin + Eigen::Vector3d(-4095.12345, 4095.6789, -0.001)};
  for (const auto& p : pts) {
    ASSERT_TRUE(cloud.FitsLocal(p));
    cloud.AddGlobal(p);
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_LT((cloud.GlobalPosition(i) - pts[i]).cwiseAbs().maxCoeff(), 0.0005) << i;
  }
  EXPECT_FALSE(cloud.FitsLocal(origin + Eigen::Vector3d(9000, 0, 0)));
}

TEST(PointCloud, SetOriginKeepsGlobalPositions) {
  PointCloud cloud(Eigen::Vector3d(500000, 4000000, 0));
  cloud.AddGlobal({500010.123, 4000020.456, 5.789});
  cloud.SetOrigin({500100, 4000100, 0});
  EXPECT_NEAR(cloud.GlobalPosition(0).x(), 500010.123, 1e-4);
  EXPECT_NEAR(cloud.GlobalPosition(0).y(), 4000020.456, 1e-4);
  EXPECT_NEAR(cloud.GlobalPosition(0).z(), 5.789, 1e-4);
}

TEST(PointCloud, GatherMovesEveryChannel) {
  PointCloud cloud;
  for (int i = 0; i < 4; ++i) cloud.AddGlobal(Eigen::Vector3d(i, 0, 0));
  cloud.labels() = {10, 11, 12, 13};
  cloud.colors() = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  auto& f = cloud.AddField("gps_time", ScalarType::kFloat64);
  for (int i = 0; i < 4; ++i) f.Set(i, 100.5 + i);
  const std::vector<uint32_t> order = {3, 1};
  const PointCloud sub = cloud.Gather(order);
  ASSERT_EQ(sub.size(), 2u);
  EXPECT_EQ(sub.positions()[0].x(), 3.0f);
  EXPECT_EQ(sub.labels()[1], 11);
  EXPECT_EQ(sub.colors()[0], (Rgb16{10, 11, 12}));
  EXPECT_DOUBLE_EQ(sub.FindField("gps_time")->Get(0), 103.5);
  EXPECT_TRUE(sub.Validate().ok());
}

TEST(PointCloud, BytesPerPointCountsEnabledChannels) {
  PointCloud cloud;
  cloud.Resize(3);
  EXPECT_EQ(cloud.BytesPerPoint(), 12u);
  cloud.normals().resize(3);
  cloud.intensity().resize(3);
  cloud.AddField("return_number", ScalarType::kUInt8);
  EXPECT_EQ(cloud.BytesPerPoint(), 12u + 12u + 4u + 1u);
}

TEST(PointCloud, ValidateNamesInconsistentChannelAndNaN) {
  PointCloud cloud;
  cloud.Resize(2);
  cloud.labels() = {1};
  Status s = cloud.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("labels"), std::string::npos);
  cloud.labels().clear();
  cloud.positions()[1].x() = std::numeric_limits<float>::quiet_NaN();
  s = cloud.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidData);
}

TEST(PointCloud, BoundsAreGlobal) {
  PointCloud cloud(Eigen::Vector3d(1000, 2000, 0));
  EXPECT_TRUE(cloud.GlobalBounds().empty());
  cloud.AddGlobal({1001, 2002, 3});
  cloud.AddGlobal({999, 2001, -1});
  const Bounds3d b = cloud.GlobalBounds();
  EXPECT_DOUBLE_EQ(b.min.x(), 999);
  EXPECT_DOUBLE_EQ(b.max.y(), 2002);
}

}  // namespace
}  // namespace asbuilt
