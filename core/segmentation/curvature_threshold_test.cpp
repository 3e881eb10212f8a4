#include "core/segmentation/curvature_threshold.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/normal_estimation.h"

namespace asbuilt {
namespace {

// The model behind the default threshold: the median surface variation of a
// noisy plane through its k nearest points is sigma^2 / (sigma^2 + k s^2 / (2 pi)).
TEST(CurvatureThreshold, NoisePlaneModelMatchesMeasuredCurvature) {
  for (const double sigma : {0.0005, 0.001, 0.002}) {
    PointCloud cloud = testing::PlaneGrid(150, 150, 0.01, sigma, 7);
    NormalOptions no;
    no.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
    no.neighborhood.k = 50;
    no.model = NormalModel::kPlane;
    ASSERT_TRUE(EstimateNormals(cloud, no).ok());
    std::vector<float> c = cloud.curvature();
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
    const double measured = c[c.size() / 2];
    const double model = NoisePlaneCurvature({.spacing = 0.01, .noise = sigma, .samples = 1}, 50);
    EXPECT_NEAR(measured / model, 1.0, 0.25) << "sigma " << sigma << ": measured " << measured << ", model " << model;
  }
}

TEST(CurvatureThreshold, ClampedBetweenBounds) {
  EXPECT_DOUBLE_EQ(CurvatureThresholdFromNoise({.spacing = 0.01, .noise = 0.0, .samples = 1}, 50), kMinCurvatureThreshold);
  EXPECT_DOUBLE_EQ(CurvatureThresholdFromNoise({.spacing = 0.001, .noise = 0.01, .samples = 1}, 50), kMaxCurvatureThreshold);
  const CloudScale typical{.spacing = 0.0165, .noise = 0.0014, .samples = 1};
  EXPECT_NEAR(CurvatureThresholdFromNoise(typical, 50), kNoiseCurvatureFactor * NoisePlaneCurvature(typical, 50), 1e-12);
  EXPECT_DOUBLE_EQ(NoisePlaneCurvature({}, 50), 0.0);
}

}  // namespace
}  // namespace asbuilt
