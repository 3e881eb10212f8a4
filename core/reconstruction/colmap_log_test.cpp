#include "core/reconstruction/colmap_log.h"

#include <gtest/gtest.h>

namespace asbuilt::reconstruction {
namespace {

TEST(ColmapLogTest, StageCountersBecomeFractions) {
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kExtraction, "Processed file [3/12]", 12), 0.25);
  // Exhaustive blocks: row 2 of 2, column 1 of 2 -> 3 of 4 blocks.
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kMatching, "Matching block [2/2, 1/2] in 2.694s", 40), 0.75);
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kMatching, "Matching block [1/1, 1/1] in 2.694s", 3), 1.0);
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kMatching, "Matching image [5/40] in 0.1s", 40), 0.125);
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kMapping, "Registering image #12 (10)", 40), 0.25);
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kMapping, "Initializing with image pair #1 and #3", 4), 0.5);
  EXPECT_FALSE(ColmapProgressFromLine(ColmapStage::kMapping, "Retriangulation", 40).has_value());
  EXPECT_FALSE(ColmapProgressFromLine(ColmapStage::kExtraction, "Processed file [x/12]", 12).has_value());
  EXPECT_FALSE(ColmapProgressFromLine(ColmapStage::kExtraction, "Processed file [3/0]", 12).has_value());
  EXPECT_FALSE(ColmapProgressFromLine(ColmapStage::kExtraction, "Processed file [3", 12).has_value());
  EXPECT_DOUBLE_EQ(*ColmapProgressFromLine(ColmapStage::kExtraction, "Processed file [30/12]", 12), 1.0);  // clamped
}

TEST(ColmapLogTest, FailureReasonPicksTheErrorLines) {
  const std::string log =
      "Loading database\n  => No good initial image pair found.\nfoo\nF1212 Check failed: x > 0\nElapsed\n";
  EXPECT_EQ(ColmapFailureReason(log), "No good initial image pair found.; F1212 Check failed: x > 0");
  EXPECT_EQ(ColmapFailureReason("a\nlast line\n\n"), "last line");
  EXPECT_EQ(ColmapFailureReason(""), "");
  EXPECT_EQ(ColmapFailureReason("ERROR: " + std::string(1000, 'x'), 50).size(), 50u);
}

}  // namespace
}  // namespace asbuilt::reconstruction
