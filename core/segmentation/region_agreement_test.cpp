#include "core/segmentation/region_agreement.h"

#include <gtest/gtest.h>

#include <vector>

namespace asbuilt {
namespace {

TEST(RegionAgreement, IdenticalUpToRenumbering) {
  const std::vector<int32_t> a = {0, 0, 1, 1, 1, -1, 2};
  const std::vector<int32_t> b = {2, 2, 0, 0, 0, -1, 1};
  const RegionAgreement r = CompareRegionLabels(a, b);
  EXPECT_DOUBLE_EQ(r.agreement, 1.0);
  EXPECT_EQ(r.matched_regions, 3u);
  EXPECT_EQ(r.identical_regions, 3u);
}

TEST(RegionAgreement, CountsMovedAndUnlabelledPoints) {
  // One point moves from region 0 to 1, one is unlabelled in b only.
  const std::vector<int32_t> a = {0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  const std::vector<int32_t> b = {0, 0, 0, 1, 1, 1, 1, 1, 1, -1};
  const RegionAgreement r = CompareRegionLabels(a, b);
  EXPECT_DOUBLE_EQ(r.agreement, 8.0 / 10.0);
  EXPECT_EQ(r.matched_regions, 2u);
  EXPECT_EQ(r.identical_regions, 0u);
}

TEST(RegionAgreement, MergedRegionsMatchOnlyOnce) {
  const std::vector<int32_t> a = {0, 0, 0, 1, 1};
  const std::vector<int32_t> b = {0, 0, 0, 0, 0};
  const RegionAgreement r = CompareRegionLabels(a, b);
  EXPECT_EQ(r.matched_regions, 1u);
  EXPECT_DOUBLE_EQ(r.agreement, 3.0 / 5.0);
}

TEST(RegionAgreement, EmptyAndMismatchedInputs) {
  EXPECT_DOUBLE_EQ(CompareRegionLabels({}, {}).agreement, 1.0);
  const std::vector<int32_t> none = {-1, -1};
  EXPECT_DOUBLE_EQ(CompareRegionLabels(none, none).agreement, 1.0);
  const std::vector<int32_t> three = {0, 0, 0};
  EXPECT_DOUBLE_EQ(CompareRegionLabels(none, three).agreement, 0.0);
}

}  // namespace
}  // namespace asbuilt
