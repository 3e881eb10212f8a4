#include "core/reconstruction/similarity_transform.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "core/reconstruction/pose_prior_adjustment.h"
#include "core/reconstruction/synthetic_model_test_util.h"

namespace asbuilt::reconstruction {
namespace {

Similarity3 Known() {
  Similarity3 s;
  s.scale = 2.5;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  return s;
}

TEST(SimilarityTransformTest, RecoversAKnownSimilarity) {
  const Similarity3 truth = Known();
  std::vector<Eigen::Vector3d> from = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 1, 3}, {-2, 0.5, 1}};
  std::vector<Eigen::Vector3d> to;
  for (const auto& x : from) to.push_back(truth.Apply(x));
  auto s = EstimateSimilarity(from, to);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_NEAR(s->scale, 2.5, 1e-9);
  EXPECT_LT((s->rotation - truth.rotation).norm(), 1e-9);
  EXPECT_LT((s->translation - truth.translation).norm(), 1e-6);  // 1 um at a georeferenced offset
}

TEST(SimilarityTransformTest, DegenerateInputsAreTypedErrors) {
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_EQ(EstimateSimilarity(line, line).error().code, ErrorCode::kDegenerate);
  std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(EstimateSimilarity(two, two).error().code, ErrorCode::kDegenerate);
  std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(EstimateSimilarity(three, two).error().code, ErrorCode::kInvalidArgument);
  std::vector<Eigen::Vector3d> nan = {{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}};
  EXPECT_EQ(EstimateSimilarity(nan, three).error().code, ErrorCode::kInvalidArgument);
}

TEST(SimilarityTransformTest, TransformedModelKeepsItsProjections) {
  ColmapModel model = testing::SyntheticFlight(0.0);
  const double before = ReprojectionRms(model);
  const Eigen::Vector3d centre = model.images.at(3).Center();
  const Similarity3 s = Known();
  TransformModel(s, model);
  EXPECT_LT((model.images.at(3).Center() - s.Apply(centre)).norm(), 1e-6);
  EXPECT_NEAR(ReprojectionRms(model), before, 1e-6);
}

}  // namespace
}  // namespace asbuilt::reconstruction
