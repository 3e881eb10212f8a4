#include "core/segmentation/plane_pca.h"

#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <vector>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {
namespace {

bool SameBits(const LocalPca& a, const LocalPca& b) {
  return a.valid == b.valid && std::memcmp(a.normal.data(), b.normal.data(), sizeof(float) * 3) == 0 &&
         std::memcmp(a.eigenvalues.data(), b.eigenvalues.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(&a.curvature, &b.curvature, sizeof(float)) == 0;
}

// Bit for bit ComputeLocalPca's result on noisy georeferenced planes, a
// sphere and random scatter, for several neighbourhood sizes.
TEST(PlanePca, SameBitsAsComputeLocalPca) {
  const PointCloud clouds[] = {testing::PlaneGrid(60, 60, 0.01, 0.001, 2, Eigen::Vector3d(500000, 4000000, 100)),
                               testing::SpherePoints(3000, 0.3, 4), testing::RandomBox(3000, 1.0, 6)};
  size_t compared = 0, valid = 0;
  for (const PointCloud& cloud : clouds) {
    const auto& pts = cloud.positions();
    const KdTree tree(pts);
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (const int k : {3, 10, 50}) {
      for (size_t i = 0; i < pts.size(); i += 3) {
        tree.Knn(pts[i], k, idx, d2);
        const LocalPca ours = ComputePlanePca(pts, idx, pts[i]);
        ASSERT_TRUE(SameBits(ours, ComputeLocalPca(pts, idx, pts[i]))) << "point " << i << ", k " << k;
        ++compared;
        valid += ours.valid;
      }
    }
  }
  EXPECT_GT(compared, 9000u);
  EXPECT_GT(valid, compared * 9 / 10);
}

TEST(PlanePca, PlaneNormalAndCurvature) {
  const PointCloud plane = testing::PlaneGrid(20, 20, 0.01, 0.0, 1);  // z = 0, no noise
  std::vector<uint32_t> all(plane.size());
  std::iota(all.begin(), all.end(), 0u);
  const LocalPca pca = ComputePlanePca(plane.positions(), all, plane.positions()[0]);
  ASSERT_TRUE(pca.valid);
  EXPECT_GT(std::abs(pca.normal.z()), 1.0f - 1e-6f);
  EXPECT_LT(pca.curvature, 1e-9f);
}

// Too few, coincident and collinear points have no plane.
TEST(PlanePca, DegenerateNeighbourhoodsAreInvalid) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {1, 1, 1}};
  const std::vector<uint32_t> two = {0, 1}, collinear = {0, 1, 2, 3}, coincident = {4, 4, 4, 4};
  EXPECT_FALSE(ComputePlanePca(pts, two, pts[0]).valid);
  EXPECT_FALSE(ComputePlanePca(pts, collinear, pts[0]).valid);
  EXPECT_FALSE(ComputePlanePca(pts, coincident, pts[4]).valid);
  EXPECT_FALSE(ComputePlanePca(pts, {}, pts[0]).valid);
}

}  // namespace
}  // namespace asbuilt
