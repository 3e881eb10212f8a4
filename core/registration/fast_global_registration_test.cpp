#include "core/registration/fast_global_registration.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/registration/feature_matching.h"

namespace asbuilt::registration {
namespace {

// Points of a 20 x 12 x 4 m floor, a known pose, and correspondences of
// which `outlier_share` pair random points.
struct Problem {
  std::vector<Eigen::Vector3d> source, target;
  std::vector<Correspondence> matches;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
};

Problem MakeProblem(double outlier_share, double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise);
  Problem p;
  p.truth = Eigen::Translation3d(4.0, -2.5, 0.3) * Eigen::AngleAxisd(0.45, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX());
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d s(20.0 * unit(rng), 12.0 * unit(rng), 4.0 * unit(rng));
    p.source.push_back(s);
    p.target.push_back(p.truth * s + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
    const bool outlier = unit(rng) < outlier_share;
    p.matches.push_back({i, outlier ? static_cast<uint32_t>(rng() % n) : i});
  }
  return p;
}

double AngleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180.0 / M_PI;
}

TEST(FastGlobalRegistrationTest, RecoversThePoseThroughSeventyPercentOutliers) {
  const Problem p = MakeProblem(0.7, 0.01, 3);
  FgrOptions options;
  options.max_correspondence_distance = 0.05;
  auto result = OptimizeFgr(p.source, p.target, p.matches, options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_LT(AngleDeg(result->source_to_target, p.truth), 0.05);
  const Eigen::Vector3d centre(10.0, 6.0, 2.0);
  EXPECT_LT((result->source_to_target * centre - p.truth * centre).norm(), 0.005);
  // About the 30 % true matches are inliers at the end.
  EXPECT_GT(result->inliers, p.matches.size() / 5);
  EXPECT_LT(result->inliers, p.matches.size() / 2);
}

TEST(FastGlobalRegistrationTest, TupleTestKeepsConsistentMatches) {
  const Problem p = MakeProblem(0.8, 0.0, 5);
  TupleOptions options;
  options.max_tuples = 300;
  const std::vector<Correspondence> kept = TupleTest(p.matches, p.source, p.target, options);
  ASSERT_EQ(kept.size(), 900u);
  size_t true_matches = 0;
  for (const Correspondence& c : kept) true_matches += c.source == c.target ? 1 : 0;
  // 20 % of the input is true; tuples of random pairs rarely keep all three edges.
  EXPECT_GT(true_matches, kept.size() * 8 / 10);
  // The same seed gives the same tuples.
  EXPECT_EQ(TupleTest(p.matches, p.source, p.target, options).front().source, kept.front().source);
}

TEST(FastGlobalRegistrationTest, MutualMatchesNeedAgreementBothWays) {
  std::vector<FpfhFeature> a(3), b(2);
  for (size_t i = 0; i < a.size(); ++i) a[i].fill(static_cast<float>(i));  // 0, 1, 2
  b[0].fill(0.1f);                                                          // nearest a[0], and a[0]'s nearest
  b[1].fill(1.8f);  // nearest a[2]; a[1]'s nearest is b[1] too, but b[1]'s is a[2]
  auto mutual = MutualFeatureMatches(a, b);
  ASSERT_TRUE(mutual.ok());
  ASSERT_EQ(mutual->size(), 2u);
  EXPECT_EQ((*mutual)[0].source, 0u);
  EXPECT_EQ((*mutual)[0].target, 0u);
  EXPECT_EQ((*mutual)[1].source, 2u);
  EXPECT_EQ((*mutual)[1].target, 1u);
  EXPECT_FALSE(MutualFeatureMatches({}, b).ok());
}

TEST(FastGlobalRegistrationTest, TooFewCorrespondencesAreDegenerate) {
  const Problem p = MakeProblem(0.0, 0.0, 1);
  const std::vector<Correspondence> two(p.matches.begin(), p.matches.begin() + 2);
  auto result = OptimizeFgr(p.source, p.target, two, FgrOptions{});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kDegenerate);
}

}  // namespace
}  // namespace asbuilt::registration
