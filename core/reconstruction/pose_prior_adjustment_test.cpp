#include "core/reconstruction/pose_prior_adjustment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/reconstruction/similarity_transform.h"
#include "core/reconstruction/synthetic_model_test_util.h"

namespace asbuilt::reconstruction {
namespace {

// A reconstruction that drifted: bowl-shaped (the "doming" of nadir
// flights with a mis-estimated radial distortion) and 1 % large, with a
// wrong k1, in the truth's frame.
ColmapModel Domed(const ColmapModel& truth) {
  ColmapModel model = truth;
  auto warp = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    return 1.01 * Eigen::Vector3d(x.x(), x.y(), x.z() + 0.01 * (x.x() * x.x() + x.y() * x.y()));
  };
  for (auto& [id, image] : model.images) {
    const Eigen::Vector3d centre = warp(image.Center());
    image.translation = -(image.rotation * centre);
  }
  for (auto& [id, point] : model.points) point.xyz = warp(point.xyz);
  model.cameras.at(1).params[3] = 0.0;
  return model;
}

std::map<uint32_t, PositionPrior> GpsPriors(const ColmapModel& truth, double sigma, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::map<uint32_t, PositionPrior> priors;
  for (const auto& [id, image] : truth.images) {
    PositionPrior p;
    p.position = image.Center() + Eigen::Vector3d(noise(rng), noise(rng), 1.5 * noise(rng));
    p.horizontal_sigma_m = sigma;
    p.vertical_sigma_m = 1.5 * sigma;
    priors[id] = p;
  }
  return priors;
}

double MaxCentreError(const ColmapModel& model, const ColmapModel& truth) {
  double worst = 0.0;
  for (const auto& [id, image] : truth.images) {
    worst = std::max(worst, (model.images.at(id).Center() - image.Center()).norm());
  }
  return worst;
}

double MedianPointError(const ColmapModel& model, const ColmapModel& truth) {
  std::vector<double> e;
  for (const auto& [id, p] : truth.points) e.push_back((model.points.at(id).xyz - p.xyz).norm());
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

// What the pipeline does without priors: a similarity onto the GPS
// positions (model_aligner's job), nothing else.
ColmapModel AlignedOnly(ColmapModel model, const std::map<uint32_t, PositionPrior>& priors) {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [id, p] : priors) {
    from.push_back(model.images.at(id).Center());
    to.push_back(p.position);
  }
  auto s = EstimateSimilarity(from, to);
  EXPECT_TRUE(s.ok());
  TransformModel(*s, model);
  return model;
}

TEST(PosePriorAdjustmentTest, PriorsUndoDomingThatAlignmentAloneLeaves) {
  const ColmapModel truth = testing::SyntheticFlight(0.5);
  const auto priors = GpsPriors(truth, 0.02, 3);  // RTK
  const ColmapModel aligned = AlignedOnly(Domed(truth), priors);
  const double aligned_error = MaxCentreError(aligned, truth);

  ColmapModel adjusted = aligned;
  PosePriorOptions options;
  options.threads = 2;
  auto summary = AdjustWithPositionPriors(adjusted, priors, options);
  ASSERT_TRUE(summary.ok()) << summary.error().ToString();
  const double adjusted_error = MaxCentreError(adjusted, truth);
  // Doming of ~0.5 m over the flight: a similarity leaves 27 cm at the
  // worst camera and 58 cm median on the points; the adjustment gets back
  // to the GPS noise (2 / 2 / 3 cm per axis: the largest of 12 such errors
  // is ~5 cm) and the points to what 0.5 px at 20 m allows.
  const double aligned_points = MedianPointError(aligned, truth);
  const double adjusted_points = MedianPointError(adjusted, truth);
  EXPECT_GT(aligned_error, 0.2);
  EXPECT_LT(adjusted_error, 0.06);
  EXPECT_LT(adjusted_error, 0.25 * aligned_error);
  EXPECT_GT(aligned_points, 0.4);
  EXPECT_LT(adjusted_points, 0.08);
  EXPECT_NEAR(adjusted.cameras.at(1).params[3], -0.02, 0.005);  // k1 recovered
  EXPECT_LT(summary->final_reprojection_rms_px, 0.75);  // 0.5 px per axis: 0.71 px RMS, not the warp
  EXPECT_GT(summary->initial_reprojection_rms_px, 1.0);
  EXPECT_EQ(summary->priors, 12u);
  EXPECT_GT(summary->observations, 1000u);
  EXPECT_LT(summary->final_prior_rms_m, 0.05);
  EXPECT_NEAR(adjusted.MeanReprojectionError(), 0.5 * std::sqrt(3.14159 / 2.0), 0.15);  // Rayleigh mean of 0.5 px
}

TEST(PosePriorAdjustmentTest, BadInputsAreTypedErrors) {
  ColmapModel model = testing::SyntheticFlight(0.0);
  auto priors = GpsPriors(model, 0.02, 3);
  std::map<uint32_t, PositionPrior> two(priors.begin(), std::next(priors.begin(), 2));
  EXPECT_EQ(AdjustWithPositionPriors(model, two, {}).error().code, ErrorCode::kInvalidArgument);
  auto bad_sigma = priors;
  bad_sigma.begin()->second.vertical_sigma_m = 0.0;
  EXPECT_EQ(AdjustWithPositionPriors(model, bad_sigma, {}).error().code, ErrorCode::kInvalidArgument);
  auto nan = priors;
  nan.begin()->second.position.x() = NAN;
  EXPECT_EQ(AdjustWithPositionPriors(model, nan, {}).error().code, ErrorCode::kInvalidArgument);
  ColmapModel fisheye = model;
  fisheye.cameras.at(1).model_id = static_cast<int32_t>(CameraModelId::kOpenCvFisheye);
  fisheye.cameras.at(1).params.resize(8);
  EXPECT_EQ(AdjustWithPositionPriors(fisheye, priors, {}).error().code, ErrorCode::kInvalidArgument);
  PosePriorOptions absurd;
  absurd.huber_px = -1.0;
  EXPECT_EQ(AdjustWithPositionPriors(model, priors, absurd).error().code, ErrorCode::kInvalidArgument);
}

TEST(PosePriorAdjustmentTest, CancellationStopsTheSolver) {
  ColmapModel model = Domed(testing::SyntheticFlight(0.5));
  const auto priors = GpsPriors(testing::SyntheticFlight(0.5), 0.02, 3);
  Progress cancel([](std::string_view, double) { return false; });
  EXPECT_EQ(AdjustWithPositionPriors(model, priors, {}, cancel).error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::reconstruction
