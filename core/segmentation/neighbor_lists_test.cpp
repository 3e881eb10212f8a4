#include "core/segmentation/neighbor_lists.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "core/geometry/geometry_test_scenes.h"

namespace asbuilt {
namespace {

TEST(NeighborLists, AreTheKNearestByBruteForce) {
  const PointCloud cloud = testing::RandomBox(800, 1.0, 5);
  const auto& pts = cloud.positions();
  const KdTree tree(pts);
  NeighborListOptions o;
  o.k = 12;
  auto lists = FindNeighborLists(pts, tree, o);
  ASSERT_TRUE(lists.ok()) << lists.error().ToString();
  ASSERT_EQ(lists->k, 12);
  ASSERT_EQ(lists->size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    std::vector<std::pair<float, uint32_t>> d;
    for (size_t j = 0; j < pts.size(); ++j) d.push_back({(pts[j] - pts[i]).squaredNorm(), static_cast<uint32_t>(j)});
    std::sort(d.begin(), d.end());
    std::vector<uint32_t> want, got(lists->of(i).begin(), lists->of(i).end());
    for (int m = 0; m < 12; ++m) want.push_back(d[static_cast<size_t>(m)].second);
    EXPECT_EQ(got.front(), i);  // itself first (random points: no duplicates)
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "point " << i;
  }
}

TEST(NeighborLists, SameForAnyThreadCountAndVisitSeesEveryPoint) {
  const PointCloud cloud = testing::RandomBox(5000, 2.0, 9);
  const KdTree tree(cloud.positions());
  NeighborListOptions o;
  o.k = 20;
  o.threads = 1;
  auto one = FindNeighborLists(cloud.positions(), tree, o);
  ASSERT_TRUE(one.ok());
  o.threads = 3;
  std::atomic<size_t> visited{0};
  auto three = FindNeighborLists(cloud.positions(), tree, o, {}, [&](size_t i, std::span<const uint32_t> nb) {
    EXPECT_EQ(nb.size(), 20u);
    EXPECT_LT(i, cloud.size());
    visited.fetch_add(1);
  });
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(one->indices, three->indices);
  EXPECT_EQ(visited.load(), cloud.size());
}

TEST(NeighborLists, KIsClampedToTheCloudAndBadInputIsTyped) {
  const PointCloud cloud = testing::RandomBox(7, 1.0, 1);
  const KdTree tree(cloud.positions());
  NeighborListOptions o;
  o.k = 50;
  auto lists = FindNeighborLists(cloud.positions(), tree, o);
  ASSERT_TRUE(lists.ok());
  EXPECT_EQ(lists->k, 7);
  o.k = 0;
  EXPECT_EQ(FindNeighborLists(cloud.positions(), tree, o).error().code, ErrorCode::kInvalidArgument);
  o.k = 1001;
  EXPECT_EQ(FindNeighborLists(cloud.positions(), tree, o).error().code, ErrorCode::kInvalidArgument);
  o.k = 5;
  const PointCloud other = testing::RandomBox(9, 1.0, 2);
  EXPECT_EQ(FindNeighborLists(other.positions(), tree, o).error().code, ErrorCode::kInvalidArgument);
  const KdTree empty_tree(std::span<const Eigen::Vector3f>{});
  EXPECT_EQ(FindNeighborLists({}, empty_tree, o).error().code, ErrorCode::kInvalidData);
  const Progress cancel([](std::string_view, double) { return false; }, std::chrono::milliseconds(0));
  EXPECT_EQ(FindNeighborLists(cloud.positions(), tree, o, cancel).error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt
