#include "core/geometry/kdtree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

#include "core/geometry/geometry_test_scenes.h"

namespace asbuilt {
namespace {

std::vector<std::pair<float, uint32_t>> BruteSorted(const std::vector<Eigen::Vector3f>& pts,
                                                    const Eigen::Vector3f& q) {
  std::vector<std::pair<float, uint32_t>> all;
  for (uint32_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - q).squaredNorm(), i});
  std::sort(all.begin(), all.end());
  return all;
}

TEST(KdTree, KnnMatchesBruteForce) {
  const PointCloud cloud = testing::RandomBox(3000, 1.0, 7);
  const KdTree tree(cloud.positions());
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  testing::TestRng rng(3);
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3f query(rng.Uniform(), rng.Uniform(), rng.Uniform());
    const auto brute = BruteSorted(cloud.positions(), query);
    tree.Knn(query, 17, idx, d2);
    ASSERT_EQ(idx.size(), 17u);
    for (size_t i = 0; i < idx.size(); ++i) {
      EXPECT_FLOAT_EQ(d2[i], brute[i].first);
      EXPECT_EQ(idx[i], brute[i].second);
    }
  }
}

TEST(KdTree, RadiusAndRadiusKnnMatchBruteForce) {
  const PointCloud cloud = testing::RandomBox(3000, 1.0, 8);
  const KdTree tree(cloud.positions());
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  for (uint32_t q = 0; q < 3000; q += 97) {
    const Eigen::Vector3f query = cloud.positions()[q];
    const auto brute = BruteSorted(cloud.positions(), query);
    const float r = 0.08f;
    std::set<uint32_t> expected;
    for (const auto& [d, i] : brute) {
      if (d <= r * r) expected.insert(i);
    }
    tree.Radius(query, r, idx, d2);
    EXPECT_EQ(std::set<uint32_t>(idx.begin(), idx.end()), expected);

    tree.RadiusCapped(query, r, 5, idx, d2);
    ASSERT_EQ(idx.size(), std::min<size_t>(5, expected.size()));
    const std::set<uint32_t> capped(idx.begin(), idx.end());
    for (size_t i = 0; i < idx.size(); ++i) EXPECT_TRUE(capped.count(brute[i].second));  // the 5 nearest
    tree.RadiusCapped(query, r, 100000, idx, d2);
    EXPECT_EQ(std::set<uint32_t>(idx.begin(), idx.end()), expected);
    tree.RadiusCapped(query, std::numeric_limits<float>::infinity(), 7, idx, d2);
    ASSERT_EQ(idx.size(), 7u);  // unbounded radius = the 7 nearest
    for (size_t i = 0; i < idx.size(); ++i) EXPECT_EQ(idx[i], brute[i].second);

    tree.RadiusKnn(query, r, 5, idx, d2);
    ASSERT_EQ(idx.size(), std::min<size_t>(5, expected.size()));
    for (size_t i = 0; i < idx.size(); ++i) EXPECT_EQ(idx[i], brute[i].second);
    EXPECT_EQ(idx[0], q);  // a cloud point finds itself first
  }
}

TEST(KdTree, EmptyAndSmallClouds) {
  std::vector<Eigen::Vector3f> none;
  const KdTree empty(none);
  std::vector<uint32_t> idx{1, 2};
  std::vector<float> d2{1, 2};
  empty.Knn(Eigen::Vector3f::Zero(), 5, idx, d2);
  EXPECT_TRUE(idx.empty());
  empty.Radius(Eigen::Vector3f::Zero(), 1.0f, idx, d2);
  EXPECT_TRUE(idx.empty());

  std::vector<Eigen::Vector3f> two = {{0, 0, 0}, {1, 0, 0}};
  const KdTree small(two);
  small.Knn(Eigen::Vector3f(0.9f, 0, 0), 10, idx, d2);
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0], 1u);
}

}  // namespace
}  // namespace asbuilt
