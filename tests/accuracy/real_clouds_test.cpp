// The preprocessing methods on real sensor clouds from outside the project
// ($ASBUILT_REAL_DATA/pcl-test-clouds; skipped when not given): the defaults
// derived from the data must work on files we did not generate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/geometry/kdtree.h"
#include "core/geometry/local_pca.h"
#include "core/geometry/normal_estimation.h"
#include "core/geometry/statistical_outlier_removal.h"
#include "core/geometry/voxel_downsample.h"
#include "core/io/cloud_io.h"
#include "tests/support/test_support.h"

namespace asbuilt {
namespace {

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d x = a.cast<double>().normalized(), y = b.cast<double>().normalized();
  return std::atan2(x.cross(y).norm(), std::abs(x.dot(y))) * 180.0 / M_PI;
}

TEST(RealClouds, DefaultsWorkOnEveryPclCloud) {
  ASBUILT_REQUIRE_REAL_DATA(folder, "pcl-test-clouds");
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".pcd") continue;
    ++files;
    SCOPED_TRACE(entry.path().filename().string());
    auto read = io::ReadPointCloud(entry.path().string());
    ASSERT_TRUE(read.ok()) << read.error().ToString();
    PointCloud cloud = std::move(read->cloud);
    cloud.normals().clear();
    cloud.curvature().clear();

    auto normals = EstimateNormals(cloud);
    ASSERT_TRUE(normals.ok()) << normals.error().ToString();
    EXPECT_GT(normals->scale.spacing, 0.0);
    EXPECT_LT(normals->scale.spacing, 0.1);  // these are 0.1 mm - 3 cm clouds
    EXPECT_EQ(normals->invalid, 0u);
    for (size_t i = 0; i < cloud.size(); ++i) {
      ASSERT_TRUE(cloud.normals()[i].allFinite()) << i;
      ASSERT_NEAR(cloud.normals()[i].norm(), 1.0f, 1e-4f);
    }

    const KdTree tree(cloud.positions());
    auto sor = FindStatisticalOutliers(cloud, tree);
    ASSERT_TRUE(sor.ok()) << sor.error().ToString();
    EXPECT_LT(sor->outliers, cloud.size() / 10);  // 2 sigma keeps the bulk of a real scan

    auto voxel = VoxelDownsample(cloud, {.voxel_size = 2.0 * normals->scale.spacing});
    ASSERT_TRUE(voxel.ok());
    EXPECT_LT(voxel->size(), cloud.size());
    EXPECT_GT(voxel->size(), cloud.size() / 20);
    std::printf("%-40s %7zu points  spacing %6.2f mm  noise %5.2f mm  radius %6.2f mm  SOR %5zu\n",
                entry.path().filename().c_str(), cloud.size(), 1000 * normals->scale.spacing,
                1000 * normals->scale.noise, 1000 * normals->radius, sor->outliers);
  }
  EXPECT_GE(files, 5u);
}

TEST(RealClouds, PlaneTestNormalsBeatTheFilesPclNormals) {
  // sac_plane_test.pcd is one noisy plane and carries normals PCL computed
  // (with a neighbourhood chosen by whoever wrote it). The plane's own
  // normal, from a PCA of the whole cloud, is the reference both are held to.
  ASBUILT_REQUIRE_REAL_DATA(path, "pcl-test-clouds/sac_plane_test.pcd");
  auto read = io::ReadPointCloud(path.string());
  ASSERT_TRUE(read.ok());
  PointCloud cloud = std::move(read->cloud);
  const std::vector<Eigen::Vector3f> stored = cloud.normals();
  // The file is made for RANSAC tests (a plane plus clutter): refit the
  // plane on the points near it a few times (trimmed least squares).
  const auto& pts = cloud.positions();
  std::vector<uint32_t> inliers(cloud.size());
  for (uint32_t i = 0; i < inliers.size(); ++i) inliers[i] = i;
  LocalPca whole;
  for (int round = 0; round < 5; ++round) {
    whole = ComputeLocalPca(pts, inliers, pts[0]);
    ASSERT_TRUE(whole.valid);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const uint32_t i : inliers) centroid += pts[i];
    centroid /= static_cast<float>(inliers.size());
    std::vector<float> dist(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) dist[i] = std::abs(whole.normal.dot(pts[i] - centroid));
    std::vector<float> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float cut = 3.0f * sorted[sorted.size() / 2];
    inliers.clear();
    for (uint32_t i = 0; i < pts.size(); ++i) {
      if (dist[i] <= cut) inliers.push_back(i);
    }
  }
  ASSERT_GT(inliers.size(), cloud.size() / 2);
  ASSERT_LT(whole.curvature, 0.005f);  // the inliers are a plane
  ASSERT_TRUE(EstimateNormals(cloud).ok());
  auto median_to_plane = [&](const std::vector<Eigen::Vector3f>& normals) {
    std::vector<double> e;
    for (const uint32_t i : inliers) {
      if (normals[i].allFinite()) e.push_back(AngleDeg(normals[i], whole.normal));
    }
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  };
  const double ours = median_to_plane(cloud.normals());
  const double file = median_to_plane(stored);
  std::printf("sac_plane_test: median angle to the plane: ours %.2f deg, the file's PCL normals %.2f deg\n",
              ours, file);
  EXPECT_LT(ours, 3.0);
  EXPECT_LT(ours, file);
}

}  // namespace
}  // namespace asbuilt
