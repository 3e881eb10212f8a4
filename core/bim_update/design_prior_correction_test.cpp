#include "core/bim_update/design_prior_correction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/bim_update/bim_update_test_scene.h"

namespace asbuilt::bim {
namespace {

bool IsSegment(DesignKind k) { return k == DesignKind::kPipeSegment || k == DesignKind::kDuctSegment; }

struct Errors {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  double max = 0.0;
  void Add(const Eigen::Vector3d& e) {
    sum += e.cwiseAbs();
    ++n;
    max = std::max(max, e.cwiseAbs().maxCoeff());
  }
  Eigen::Vector3d Mean() const { return sum / std::max(n, 1); }
};

TEST(DesignPriorCorrection, PipeEndsSeenShortOfTheirFittingsComeBackToTheTrueEnds) {
  const auto scene = testing::MakeTestScene(Eigen::Vector3d(500000.0, 4000000.0, 100.0), 5);
  auto match = MatchToDesign(scene.design, scene.scan);
  ASSERT_TRUE(match.ok());
  auto corrected = CorrectWithDesignPriors(scene.design, scene.scan, *match);
  ASSERT_TRUE(corrected.ok()) << corrected.error().ToString();
  Errors before, after;
  for (size_t d = 0; d < scene.design.components.size(); ++d) {
    const DesignComponent& truth = scene.truth.components[d];
    const CorrectedComponent& c = corrected->design[d];
    ASSERT_TRUE(c.present) << truth.guid;
    ASSERT_TRUE(c.placed) << truth.guid;
    after.Add(c.start - truth.start);
    after.Add(c.end - truth.end);
    EXPECT_LT((c.start - truth.start).norm() + (c.end - truth.end).norm(), 0.01) << truth.guid;
    if (IsSegment(truth.kind)) {
      const AsBuiltSegment& seen = scene.scan.segments[static_cast<size_t>(match->design[d].segments[0])];
      const bool same = (seen.start - truth.start).norm() < (seen.end - truth.start).norm();
      before.Add((same ? seen.start : seen.end) - truth.start);
      before.Add((same ? seen.end : seen.start) - truth.end);
    }
  }
  // The seen ends are 2-10 cm short; corrected to the fittings' design
  // dimensions on the as-built axes they come within the axes' noise.
  EXPECT_GT(before.Mean().maxCoeff(), 0.01);
  EXPECT_LT(after.Mean().maxCoeff(), 0.002) << after.Mean().transpose();
  EXPECT_LT(after.max, 0.005);
  // The extra pipe is reported as extra, where it was seen.
  const CorrectedComponent& extra = corrected->extra.back();
  EXPECT_TRUE(extra.present);
  EXPECT_NEAR(extra.start.x(), 500010.0, 1e-3);
}

TEST(DesignPriorCorrection, AScannedSizeThatDiffersFromTheDesignIsKeptAndFlagged) {
  auto scene = testing::MakeTestScene(Eigen::Vector3d::Zero(), 6, false);
  for (auto& s : scene.scan.segments)
    if (s.kind == DesignKind::kPipeSegment && std::abs(s.section.radius - 0.05715) < 1e-6) s.section.radius = 0.0603;
  auto match = MatchToDesign(scene.design, scene.scan);
  ASSERT_TRUE(match.ok());
  auto corrected = CorrectWithDesignPriors(scene.design, scene.scan, *match);
  ASSERT_TRUE(corrected.ok());
  // 5.5 % larger: within the snap tolerance, the design's size stands.
  EXPECT_FALSE(corrected->design[2].size_differs);
  EXPECT_DOUBLE_EQ(corrected->design[2].section.radius, 0.05715);
  CorrectionOptions strict;
  strict.size_snap_tolerance = 0.02;
  corrected = CorrectWithDesignPriors(scene.design, scene.scan, *match, strict);
  ASSERT_TRUE(corrected.ok());
  EXPECT_TRUE(corrected->design[2].size_differs);
  EXPECT_NEAR(corrected->design[2].section.radius, 0.0603, 1e-9);
}

TEST(DesignPriorCorrection, AMismatchedResultOrAbsurdOptionsAreRefused) {
  const auto scene = testing::MakeTestScene(Eigen::Vector3d::Zero(), 7);
  auto match = MatchToDesign(scene.design, scene.scan);
  ASSERT_TRUE(match.ok());
  MatchResult wrong = *match;
  wrong.design.pop_back();
  EXPECT_EQ(CorrectWithDesignPriors(scene.design, scene.scan, wrong).error().code, ErrorCode::kInvalidArgument);
  CorrectionOptions o;
  o.size_snap_tolerance = -1;
  EXPECT_EQ(CorrectWithDesignPriors(scene.design, scene.scan, *match, o).error().code,
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::bim
