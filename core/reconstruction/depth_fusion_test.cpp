#include "core/reconstruction/depth_fusion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/reconstruction/stereo_test_scene.h"

namespace asbuilt::reconstruction {
namespace {

using testing::TexturedPlane;

struct Views {
  TexturedPlane plane;
  std::vector<StereoView> views;
  std::vector<DepthMap> maps;
  std::vector<FusionInput> Inputs() const {
    std::vector<FusionInput> in;
    for (size_t i = 0; i < views.size(); ++i) {
      FusionInput f{&views[i], &maps[i], {}};
      for (size_t j = 0; j < views.size(); ++j) {
        if (j != i) f.sources.push_back(j);
      }
      in.push_back(f);
    }
    return in;
  }
};

Views Five() {
  Views v;
  const Eigen::Vector3d offsets[] = {{0, 0, 0}, {1.5, 0, 0}, {-1.5, 0, 0}, {0, 1.5, 0}, {0, -1.5, 0}};
  uint32_t id = 1;
  for (const auto& o : offsets) {
    v.views.push_back(testing::RenderPlaneView(v.plane, id++, Eigen::Vector3d(0, 0, 10) + o, o * 0.2));
    v.maps.push_back(testing::TrueDepthMap(v.plane, v.views.back()));
  }
  return v;
}

TEST(DepthFusionTest, ExactDepthMapsFuseOntoThePlaneOncePerSurfacePatch) {
  const Views v = Five();
  auto fused = FuseDepthMaps(v.Inputs(), {});
  ASSERT_TRUE(fused.ok()) << fused.error().ToString();
  ASSERT_GT(fused->size(), 10000u);
  // Every view sees ~19000 pixels of plane; used pixels are not fused
  // again, so the cloud holds about one view's worth, not five.
  EXPECT_LT(fused->size(), 2 * v.views[0].width * v.views[0].height);
  double worst = 0.0;
  for (const auto& p : fused->positions) worst = std::max(worst, testing::DistanceToPlane(v.plane, p));
  EXPECT_LT(worst, 1e-3);  // the mean of points on a plane stays on it (float depths: ~1e-5 m)
  for (size_t i = 0; i < fused->size(); ++i) {
    EXPECT_GE(fused->views[i], 3);
    EXPECT_GT(fused->normals[i].cast<double>().dot(v.plane.Normal()), 0.999);
  }
}

TEST(DepthFusionTest, AViewThatDisagreesIsOutvotedAndAlonePointsAreDropped) {
  Views v = Five();
  for (float& d : v.maps[1].depth) d *= 1.05f;  // 5 % too deep: beyond max_depth_error
  auto fused = FuseDepthMaps(v.Inputs(), {});
  ASSERT_TRUE(fused.ok());
  double worst = 0.0;
  for (const auto& p : fused->positions) worst = std::max(worst, testing::DistanceToPlane(v.plane, p));
  EXPECT_LT(worst, 1e-3);  // nothing from the wrong view

  FusionOptions strict;
  strict.min_consistent_views = 5;  // more sources than any view has
  auto none = FuseDepthMaps(v.Inputs(), strict);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->size(), 0u);
}

TEST(DepthFusionTest, BadInputsAreInvalidArguments) {
  const Views v = Five();
  auto inputs = v.Inputs();
  inputs[0].sources.push_back(0);
  EXPECT_EQ(FuseDepthMaps(inputs, {}).error().code, ErrorCode::kInvalidArgument);
  inputs = v.Inputs();
  inputs[0].sources.push_back(99);
  EXPECT_EQ(FuseDepthMaps(inputs, {}).error().code, ErrorCode::kInvalidArgument);
  DepthMap small;
  small.width = 2, small.height = 2, small.depth.assign(4, 1.0f), small.normal.assign(4, Eigen::Vector3f::UnitZ());
  inputs = v.Inputs();
  inputs[2].depth = &small;
  EXPECT_EQ(FuseDepthMaps(inputs, {}).error().code, ErrorCode::kInvalidArgument);
  FusionOptions bad;
  bad.max_depth_error = 0.0;
  EXPECT_EQ(FuseDepthMaps(v.Inputs(), bad).error().code, ErrorCode::kInvalidArgument);
  EXPECT_TRUE(FuseDepthMaps({}, {}).ok());
  EXPECT_EQ(FuseDepthMaps({}, {})->size(), 0u);
}

}  // namespace
}  // namespace asbuilt::reconstruction
