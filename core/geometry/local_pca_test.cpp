#include "core/geometry/local_pca.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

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

// The straightforward formulation (an Eigen vector sum) that ComputeLocalPca's
// register-friendly accumulation replaced for speed: the estimator the
// preparation matches PCL with.
LocalPca ReferencePca(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                      const Eigen::Vector3f& center) {
  LocalPca out;
  const size_t n = indices.size();
  if (n < 3) return out;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const uint32_t i : indices) {
    const Eigen::Vector3d d = (points[i] - center).cast<double>();
    sum += d;
    xx += d.x() * d.x();
    xy += d.x() * d.y();
    xz += d.x() * d.z();
    yy += d.y() * d.y();
    yz += d.y() * d.z();
    zz += d.z() * d.z();
  }
  const double inv = 1.0 / static_cast<double>(n);
  const Eigen::Vector3d mean = sum * inv;
  Eigen::Matrix3d cov;
  cov(0, 0) = xx * inv - mean.x() * mean.x();
  cov(0, 1) = xy * inv - mean.x() * mean.y();
  cov(0, 2) = xz * inv - mean.x() * mean.z();
  cov(1, 1) = yy * inv - mean.y() * mean.y();
  cov(1, 2) = yz * inv - mean.y() * mean.z();
  cov(2, 2) = zz * inv - mean.z() * mean.z();
  cov(1, 0) = cov(0, 1);
  cov(2, 0) = cov(0, 2);
  cov(2, 1) = cov(1, 2);
  const double trace = cov.trace();
  if (!(trace > 0.0)) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov / trace);
  out.eigenvalues = solver.eigenvalues() * trace;
  out.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  out.curvature = static_cast<float>(solver.eigenvalues()[0]);
  out.valid = out.normal.allFinite() && solver.eigenvalues()[1] > 1e-6;
  return out;
}

// Bit for bit the straightforward formulation's result on noisy
// georeferenced planes, a sphere and random scatter, for several
// neighbourhood sizes.
TEST(LocalPca, SameBitsAsTheStraightforwardSums) {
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
        const LocalPca ours = ComputeLocalPca(pts, idx, pts[i]);
        ASSERT_TRUE(SameBits(ours, ReferencePca(pts, idx, pts[i]))) << "point " << i << ", k " << k;
        ++compared;
        valid += ours.valid;
      }
    }
  }
  EXPECT_GT(compared, 9000u);
  EXPECT_GT(valid, compared * 9 / 10);
}

TEST(LocalPca, PlaneNormalAndCurvature) {
  const PointCloud plane = testing::PlaneGrid(20, 20, 0.01, 0.0, 1);  // z = 0, no noise
  std::vector<uint32_t> all(plane.size());
  std::iota(all.begin(), all.end(), 0u);
  const LocalPca pca = ComputeLocalPca(plane.positions(), all, plane.positions()[0]);
  ASSERT_TRUE(pca.valid);
  EXPECT_GT(std::abs(pca.normal.z()), 1.0f - 1e-6f);
  EXPECT_LT(pca.curvature, 1e-9f);
}

// Too few, coincident and collinear points have no plane.
TEST(LocalPca, DegenerateNeighbourhoodsAreInvalid) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {1, 1, 1}};
  const std::vector<uint32_t> two = {0, 1}, collinear = {0, 1, 2, 3}, coincident = {4, 4, 4, 4};
  EXPECT_FALSE(ComputeLocalPca(pts, two, pts[0]).valid);
  EXPECT_FALSE(ComputeLocalPca(pts, collinear, pts[0]).valid);
  EXPECT_FALSE(ComputeLocalPca(pts, coincident, pts[4]).valid);
  EXPECT_FALSE(ComputeLocalPca(pts, {}, pts[0]).valid);
}

}  // namespace
}  // namespace asbuilt
