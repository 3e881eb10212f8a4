#include "core/io/las/las_write_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::io::las {
namespace {

using ::testing::HasSubstr;

LasFormatChoice Choose(const LasCloudTraits& t, int minor = 0) {
  auto c = ChoosePointFormat(t, minor);
  EXPECT_TRUE(c.ok()) << c.error().message;
  return c.ok() ? *c : LasFormatChoice{-1, -1};
}

TEST(LasWritePlan, FormatFollowsTheChannels) {
  LasCloudTraits t;
  t.point_count = 10;
  EXPECT_EQ(Choose(t).point_format, 0);
  EXPECT_EQ(Choose(t).minor_version, 2);
  t.has_gps_time = true;
  EXPECT_EQ(Choose(t).point_format, 1);
  t.has_colors = true;
  EXPECT_EQ(Choose(t).point_format, 3);
  t.has_gps_time = false;
  EXPECT_EQ(Choose(t).point_format, 2);
  t.has_wave = true;
  EXPECT_EQ(Choose(t).point_format, 5);
  EXPECT_EQ(Choose(t).minor_version, 3);
  t.has_colors = false;
  EXPECT_EQ(Choose(t).point_format, 4);
}

TEST(LasWritePlan, Las14FormatsWhenTheCloudNeedsThem) {
  LasCloudTraits t;
  t.point_count = 10;
  t.max_label = 32;
  EXPECT_EQ(Choose(t).point_format, 6);
  EXPECT_EQ(Choose(t).minor_version, 4);
  t.has_colors = true;
  EXPECT_EQ(Choose(t).point_format, 7);
  t.has_nir = true;
  EXPECT_EQ(Choose(t).point_format, 8);
  t.has_wave = true;
  EXPECT_EQ(Choose(t).point_format, 10);
  LasCloudTraits big;
  big.point_count = 5'000'000'000ull;  // more than 4 Gi points
  EXPECT_EQ(Choose(big).point_format, 6);
  LasCloudTraits channel;
  channel.has_scanner_channel = true;
  EXPECT_EQ(Choose(channel).point_format, 6);
  LasCloudTraits returns;
  returns.max_return = 9;
  EXPECT_EQ(Choose(returns).point_format, 6);
  LasCloudTraits overlap;
  overlap.has_overlap_flag = true;
  EXPECT_EQ(Choose(overlap).point_format, 6);
  LasCloudTraits plain;
  EXPECT_EQ(Choose(plain, 4).point_format, 6);  // forced 1.4 uses the 1.4 formats
  EXPECT_EQ(Choose(plain, 3).point_format, 0);
  EXPECT_EQ(Choose(plain, 3).minor_version, 3);
}

TEST(LasWritePlan, ImpossibleVersionsAndLabelsAreErrors) {
  LasCloudTraits t;
  t.max_label = 40;
  auto c = ChoosePointFormat(t, 2);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(c.error().message, HasSubstr("class labels above 31"));
  LasCloudTraits colors;
  colors.has_colors = true;
  c = ChoosePointFormat(colors, 1);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error().message, HasSubstr("needs LAS 1.2"));
  LasCloudTraits labels;
  labels.max_label = 256;
  EXPECT_FALSE(ChoosePointFormat(labels, 0).ok());
  labels.max_label = 3;
  labels.min_label = -2;
  EXPECT_FALSE(ChoosePointFormat(labels, 0).ok());
  EXPECT_FALSE(ChoosePointFormat(LasCloudTraits{}, 7).ok());
}

TEST(LasWritePlan, InspectReadsChannelsAndFields) {
  PointCloud cloud;
  for (int i = 0; i < 3; ++i) cloud.AddGlobal(Eigen::Vector3d(i, 0, 0));
  cloud.labels() = {-1, 7, 40};
  cloud.AddField("number_of_returns", ScalarType::kUInt8).Set(2, 9);
  cloud.AddField("classification_flags", ScalarType::kUInt8).Set(1, 8);
  cloud.AddField("wave_x_t", ScalarType::kFloat32);
  const LasCloudTraits t = InspectCloud(cloud);
  EXPECT_EQ(t.min_label, -1);
  EXPECT_EQ(t.max_label, 40);
  EXPECT_EQ(t.max_return, 9);
  EXPECT_TRUE(t.has_overlap_flag);
  EXPECT_TRUE(t.has_wave);
  EXPECT_FALSE(t.has_colors);
}

Bounds3d Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Bounds3d b;
  b.Extend(lo);
  b.Extend(hi);
  return b;
}

TEST(LasWritePlan, ScaleIsTheFinestThatFitsAroundTheOrigin) {
  const Eigen::Vector3d origin(500000, 4000000, 0);
  auto p = ChooseScaleAndOffset(Box(origin - Eigen::Vector3d(100, 100, 10), origin + Eigen::Vector3d(100, 100, 10)),
                                origin, 0.0, {});
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->scale[0], 0.0001);
  EXPECT_EQ(p->offset[0], 500000);
  EXPECT_EQ(p->offset[1], 4000000);
  // 1000 km across: 0.0001 m steps overflow int32 (214 km), 0.001 m fit.
  p = ChooseScaleAndOffset(Box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e6, 0, 0)),
                           Eigen::Vector3d(5e5, 0, 0), 0.0, {});
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->scale[0], 0.001);
  // A cloud whose origin is far from its points gets the rounded centre.
  p = ChooseScaleAndOffset(Box(Eigen::Vector3d(600000.4, 0, 0), Eigen::Vector3d(600010.2, 1, 1)),
                           Eigen::Vector3d::Zero(), 0.0, {});
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->scale[0], 0.0001);
  EXPECT_EQ(p->offset[0], 600005.0);
}

TEST(LasWritePlan, BadScalesAndExtentsAreErrors) {
  const Bounds3d unit = Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  for (double s : {-0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto p = ChooseScaleAndOffset(unit, Eigen::Vector3d::Zero(), s, {});
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.error().code, ErrorCode::kInvalidArgument);
    EXPECT_THAT(p.error().message, HasSubstr("las_scale"));
  }
  auto p = ChooseScaleAndOffset(Box(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e8, 0, 0)),
                                Eigen::Vector3d::Zero(), 0.0, {});
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(p.error().message, HasSubstr("too much for 32-bit"));
  EXPECT_FALSE(ChooseScaleAndOffset(Bounds3d{}, Eigen::Vector3d::Zero(), 0.0, {}).ok());
}

}  // namespace
}  // namespace asbuilt::io::las
