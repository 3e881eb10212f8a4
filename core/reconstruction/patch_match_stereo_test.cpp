#include "core/reconstruction/patch_match_stereo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/reconstruction/stereo_test_scene.h"

namespace asbuilt::reconstruction {
namespace {

using testing::RenderPlaneView;
using testing::TexturedPlane;

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

struct PlaneViews {
  TexturedPlane plane;
  StereoView ref;
  std::vector<StereoView> sources;
  std::vector<const StereoView*> pointers() const {
    std::vector<const StereoView*> p;
    for (const auto& s : sources) p.push_back(&s);
    return p;
  }
};

PlaneViews FourSources() {
  PlaneViews v;
  v.ref = RenderPlaneView(v.plane, 1, {0.0, 0.0, 10.0}, {0.0, 0.0, 0.0});
  const Eigen::Vector3d offsets[] = {{1.5, 0, 0}, {-1.5, 0, 0}, {0, 1.5, 0}, {0, -1.5, 0}};
  uint32_t id = 2;
  for (const auto& o : offsets) v.sources.push_back(RenderPlaneView(v.plane, id++, Eigen::Vector3d(0, 0, 10) + o, o * 0.2));
  return v;
}

TEST(PatchMatchStereoTest, SlantedTexturedPlaneDepthAndNormal) {
  const PlaneViews v = FourSources();
  PatchMatchOptions options;
  options.threads = 2;
  auto map = ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, options);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  std::vector<double> depth_errors, normal_errors;
  size_t interior = 0, valid = 0;
  const Eigen::Vector3f true_normal = (v.ref.rotation * v.plane.Normal()).cast<float>();
  for (int y = 8; y < v.ref.height - 8; ++y) {
    for (int x = 8; x < v.ref.width - 8; ++x) {
      ++interior;
      const size_t i = static_cast<size_t>(y) * v.ref.width + x;
      if (!map->Valid(i)) continue;
      ++valid;
      const double truth = testing::TrueDepth(v.plane, v.ref, x, y);
      depth_errors.push_back(std::abs(map->depth[i] - truth) / truth);
      normal_errors.push_back(std::acos(std::clamp<double>(map->normal[i].dot(true_normal), -1.0, 1.0)) * 57.2958);
    }
  }
  // 1.5 m baseline at 10 m with f = 150 px: 1 px of disparity is ~4.5 %
  // of depth, so the median 0.3 % is ~1/15 px.
  EXPECT_GT(static_cast<double>(valid) / interior, 0.85);
  EXPECT_LT(Percentile(depth_errors, 0.5), 0.003);
  EXPECT_LT(Percentile(depth_errors, 0.9), 0.01);
  EXPECT_LT(Percentile(normal_errors, 0.5), 6.0);
}

TEST(PatchMatchStereoTest, ThreadCountDoesNotChangeTheResult) {
  const PlaneViews v = FourSources();
  PatchMatchOptions options;
  options.iterations = 2;
  options.threads = 1;
  auto one = ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, options);
  options.threads = 2;
  auto two = ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, options);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one->depth, two->depth);
}

TEST(PatchMatchStereoTest, UntexturedPixelsAreLeftInvalid) {
  PlaneViews v = FourSources();
  for (float& g : v.ref.gray.values) g = 0.5f;  // a blank reference
  auto map = ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, {});
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->ValidCount(), 0u);
}

TEST(PatchMatchStereoTest, AbsurdInputsAreInvalidArguments) {
  const PlaneViews v = FourSources();
  EXPECT_EQ(ComputeDepthMap(v.ref, {}, 5.0, 20.0, {}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 0.0, 20.0, {}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 20.0, 5.0, {}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 5.0, NAN, {}).error().code, ErrorCode::kInvalidArgument);
  PatchMatchOptions bad;
  bad.window_radius = 0;
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, bad).error().code, ErrorCode::kInvalidArgument);
  bad = {};
  bad.min_ncc = 1.0;
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, bad).error().code, ErrorCode::kInvalidArgument);
}

TEST(PatchMatchStereoTest, CancelledBetweenPasses) {
  const PlaneViews v = FourSources();
  Progress cancel([](std::string_view, double) { return false; });
  EXPECT_EQ(ComputeDepthMap(v.ref, v.pointers(), 5.0, 20.0, {}, cancel).error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::reconstruction
