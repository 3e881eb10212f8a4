#include "core/bim_scan/class_metrics.h"

#include <gtest/gtest.h>

#include <vector>

namespace asbuilt::bim_scan {
namespace {

using bim::ScanClass;

TEST(ClassMetrics, CountsAndRatiosOnAHandMadeExample) {
  // truth:     pipe pipe pipe elbow elbow structure
  // predicted: pipe pipe elbow elbow pipe structure
  const std::vector<ScanClass> truth = {ScanClass::kPipe,  ScanClass::kPipe,  ScanClass::kPipe,
                                        ScanClass::kElbow, ScanClass::kElbow, ScanClass::kStructure};
  const std::vector<ScanClass> predicted = {ScanClass::kPipe,  ScanClass::kPipe, ScanClass::kElbow,
                                            ScanClass::kElbow, ScanClass::kPipe, ScanClass::kStructure};
  auto m = ScoreClasses(predicted, truth);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  const ClassScore& pipe = m->Of(ScanClass::kPipe);
  EXPECT_EQ(pipe.true_positives, 2u);
  EXPECT_EQ(pipe.false_positives, 1u);
  EXPECT_EQ(pipe.false_negatives, 1u);
  EXPECT_DOUBLE_EQ(pipe.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pipe.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pipe.iou, 0.5);
  const ClassScore& elbow = m->Of(ScanClass::kElbow);
  EXPECT_DOUBLE_EQ(elbow.iou, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m->Of(ScanClass::kStructure).iou, 1.0);
  // Only pipe and elbow are MEP classes in the truth; structure is left out.
  EXPECT_EQ(m->mean_iou_classes, 2);
  EXPECT_DOUBLE_EQ(m->mean_iou, 0.5 * (0.5 + 1.0 / 3.0));
  EXPECT_DOUBLE_EQ(m->overall_accuracy, 4.0 / 6.0);
  EXPECT_EQ(m->Of(ScanClass::kTee).truth_points, 0u);
}

TEST(ClassMetrics, PerfectPredictionScoresOne) {
  const std::vector<ScanClass> truth = {ScanClass::kDuct, ScanClass::kTee, ScanClass::kOther, ScanClass::kReducer};
  auto m = ScoreClasses(truth, truth);
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->mean_iou, 1.0);
  EXPECT_EQ(m->mean_iou_classes, 4);
}

TEST(ClassMetrics, DegenerateInputsGiveTypedErrors) {
  const std::vector<ScanClass> one = {ScanClass::kPipe};
  const std::vector<ScanClass> two = {ScanClass::kPipe, ScanClass::kPipe};
  EXPECT_EQ(ScoreClasses(one, two).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ScoreClasses({}, {}).error().code, ErrorCode::kInvalidData);
  const std::vector<ScanClass> structure = {ScanClass::kStructure};
  EXPECT_EQ(ScoreClasses(structure, structure).error().code, ErrorCode::kDegenerate);
  const std::vector<ScanClass> bad = {static_cast<ScanClass>(42)};
  EXPECT_EQ(ScoreClasses(bad, one).error().code, ErrorCode::kInvalidData);
}

}  // namespace
}  // namespace asbuilt::bim_scan
