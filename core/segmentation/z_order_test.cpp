#include "core/segmentation/z_order.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/morton_order.h"
#include "core/segmentation/segmentation_test_scenes.h"

namespace asbuilt {
namespace {

// MortonOrder's permutation and MortonCodes' codes, for any thread count, on
// random points and on a georeferenced scan (many equal codes: ties by index).
TEST(ZOrder, SameAsMortonOrderForAnyThreadCount) {
  const PointCloud box = testing::RandomBox(300000, 3.0, 8);
  const auto scan = segmentation_testing::ScanRack(1.0, 2, Eigen::Vector3d(500000, 4000000, 100));
  for (const PointCloud* cloud : {&box, &scan.cloud}) {
    const std::vector<uint32_t> want = MortonOrder(*cloud);
    const std::vector<uint64_t> codes = MortonCodes(*cloud);
    EXPECT_EQ(ZOrderCodes(cloud->positions(), 2), codes);
    for (const int threads : {1, 2, 3, 7}) {
      const ZOrder z = ComputeZOrder(cloud->positions(), threads);
      EXPECT_EQ(z.order, want) << threads << " threads";
      ASSERT_EQ(z.sorted_codes.size(), want.size());
      EXPECT_TRUE(std::is_sorted(z.sorted_codes.begin(), z.sorted_codes.end()));
      EXPECT_EQ(z.sorted_codes[want.size() / 2], codes[want[want.size() / 2]]);
    }
  }
}

TEST(ZOrder, EmptyAndSinglePoint) {
  EXPECT_TRUE(ComputeZOrder({}, 2).order.empty());
  const std::vector<Eigen::Vector3f> one = {{1, 2, 3}};
  const ZOrder z = ComputeZOrder(one, 2);
  EXPECT_EQ(z.order, std::vector<uint32_t>{0});
  EXPECT_EQ(z.sorted_codes, std::vector<uint64_t>{0});
}

}  // namespace
}  // namespace asbuilt
