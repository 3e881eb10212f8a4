#include "core/segmentation/neighbor_lists.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <numeric>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/morton_order.h"
#include "core/segmentation/segmentation_test_scenes.h"

namespace asbuilt {
namespace {

// The k nearest of points[i] by brute force: by squared distance computed as
// the k-d tree computes it, ties by rank (index without ranks); sorted.
std::vector<uint32_t> BruteForceKnn(std::span<const Eigen::Vector3f> pts, size_t i, size_t k,
                                    std::span<const uint32_t> rank = {}) {
  struct Candidate {
    float d2;
    uint32_t rank, index;
  };
  std::vector<Candidate> all(pts.size());
  for (size_t j = 0; j < pts.size(); ++j) {
    const float dx = pts[i].x() - pts[j].x(), dy = pts[i].y() - pts[j].y(), dz = pts[i].z() - pts[j].z();
    const auto index = static_cast<uint32_t>(j);
    all[j] = {dx * dx + dy * dy + dz * dz, rank.empty() ? index : rank[j], index};
  }
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end(),
                    [](const Candidate& a, const Candidate& b) { return a.d2 != b.d2 ? a.d2 < b.d2 : a.rank < b.rank; });
  std::vector<uint32_t> want(k);
  for (size_t m = 0; m < k; ++m) want[m] = all[m].index;
  std::sort(want.begin(), want.end());
  return want;
}

std::vector<uint32_t> Sorted(std::span<const uint32_t> list) {
  std::vector<uint32_t> v(list.begin(), list.end());
  std::sort(v.begin(), v.end());
  return v;
}

// Every `stride`-th point's list equals the brute force one; returns how many differ.
size_t CountWrongLists(std::span<const Eigen::Vector3f> pts, const NeighborLists& lists, size_t stride,
                       std::span<const uint32_t> rank = {}) {
  size_t wrong = 0;
  for (size_t i = 0; i < pts.size(); i += stride) {
    wrong += Sorted(lists.of(i)) != BruteForceKnn(pts, i, static_cast<size_t>(lists.k), rank);
  }
  return wrong;
}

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
    EXPECT_NE(std::find(got.begin(), got.end(), i), got.end());  // itself included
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

// A scan: density falling with range, occlusion edges, pipes, clutter and
// outliers, and a georeferenced origin (local floats far from zero).
TEST(NeighborLists, ExactOnAScannedRack) {
  auto scan = segmentation_testing::ScanRack(1.0, 3, Eigen::Vector3d(500000, 4000000, 100));
  const auto& pts = scan.cloud.positions();
  ASSERT_GT(pts.size(), 20000u);
  const KdTree tree(pts);
  for (const int k : {1, 8, 50}) {
    auto lists = FindNeighborLists(pts, tree, {.k = k, .threads = 2, .tie_rank = {}});
    ASSERT_TRUE(lists.ok()) << lists.error().ToString();
    EXPECT_EQ(CountWrongLists(pts, *lists, 29, {}), 0u) << "k " << k;
  }
}

// Integer coordinates make the float distances exact, so many points tie at
// the k-th distance: the ones of lowest index (or rank) are taken.
TEST(NeighborLists, TiesAtTheKthDistanceGoToTheLowestRank) {
  PointCloud grid;
  for (int x = 0; x < 30; ++x) {
    for (int y = 0; y < 30; ++y) grid.AddGlobal({double(x), double(y), (x + y) % 3 == 0 ? 1.0 : 0.0});
  }
  const auto& pts = grid.positions();
  const KdTree tree(pts);
  auto by_index = FindNeighborLists(pts, tree, {.k = 10, .threads = 1, .tie_rank = {}});
  ASSERT_TRUE(by_index.ok());
  EXPECT_EQ(CountWrongLists(pts, *by_index, 1), 0u);
  std::vector<uint32_t> reversed(pts.size());
  for (size_t i = 0; i < reversed.size(); ++i) reversed[i] = static_cast<uint32_t>(pts.size() - 1 - i);
  auto by_rank = FindNeighborLists(pts, tree, {.k = 10, .threads = 3, .tie_rank = reversed});
  ASSERT_TRUE(by_rank.ok());
  EXPECT_EQ(CountWrongLists(pts, *by_rank, 1, reversed), 0u);
  EXPECT_NE(by_rank->indices, by_index->indices);  // the ties were real
}

// A Z-order copy ranked by the original indices has the original's lists.
TEST(NeighborLists, AReorderedCopyRankedByTheOriginalIndexHasTheSameLists) {
  auto scan = segmentation_testing::ScanRack(1.0, 4);
  const auto& pts = scan.cloud.positions();
  const std::vector<uint32_t> order = MortonOrder(scan.cloud);  // copy index -> original index
  std::vector<Eigen::Vector3f> copy(pts.size());
  for (size_t j = 0; j < order.size(); ++j) copy[j] = pts[order[j]];
  const KdTree tree(pts), copy_tree(copy);
  auto original = FindNeighborLists(pts, tree, {.k = 20, .threads = 2, .tie_rank = {}});
  auto reordered = FindNeighborLists(copy, copy_tree, {.k = 20, .threads = 2, .tie_rank = order});
  ASSERT_TRUE(original.ok() && reordered.ok());
  size_t different = 0;
  for (size_t j = 0; j < order.size(); ++j) {
    std::vector<uint32_t> mapped;
    for (const uint32_t n : reordered->of(j)) mapped.push_back(order[n]);
    std::sort(mapped.begin(), mapped.end());
    different += mapped != Sorted(original->of(order[j]));
  }
  EXPECT_EQ(different, 0u);
}

// Coincident points (more than a block holds), a far cluster and lone
// outliers: blocks of one finest cell and blocks spanning empty space.
TEST(NeighborLists, ExactWithCoincidentPointsClustersAndOutliers) {
  PointCloud cloud = testing::RandomBox(3000, 1.0, 11);
  for (int i = 0; i < 120; ++i) cloud.AddGlobal({0.5, 0.5, 0.5});
  const PointCloud far = testing::RandomBox(500, 0.01, 12);
  for (const auto& p : far.positions()) cloud.AddGlobal(p.cast<double>() + Eigen::Vector3d(900, -300, 40));
  for (int i = 0; i < 7; ++i) cloud.AddGlobal({100.0 * i, 3.0, -50.0 * i});
  const auto& pts = cloud.positions();
  const KdTree tree(pts);
  for (const int k : {5, 50, 200}) {
    auto lists = FindNeighborLists(pts, tree, {.k = k, .threads = 2, .tie_rank = {}});
    ASSERT_TRUE(lists.ok()) << lists.error().ToString();
    EXPECT_EQ(CountWrongLists(pts, *lists, 1), 0u) << "k " << k;
  }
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
  const std::vector<uint32_t> short_rank(3, 0);
  o.tie_rank = short_rank;
  EXPECT_EQ(FindNeighborLists(cloud.positions(), tree, o).error().code, ErrorCode::kInvalidArgument);
  o.tie_rank = {};
  std::vector<Eigen::Vector3f> nan(cloud.positions().begin(), cloud.positions().end());
  nan[3].y() = std::numeric_limits<float>::quiet_NaN();
  const KdTree nan_tree(nan);
  auto bad = FindNeighborLists(nan, nan_tree, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(bad.error().message.find("point 3"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt
