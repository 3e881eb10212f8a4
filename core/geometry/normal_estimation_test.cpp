#include "core/geometry/normal_estimation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/local_pca.h"

namespace asbuilt {
namespace {

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  // atan2 of |cross| and |dot| stays exact near 0 degrees, unlike acos.
  const Eigen::Vector3d x = a.cast<double>().normalized(), y = b.cast<double>().normalized();
  return std::atan2(x.cross(y).norm(), std::abs(x.dot(y))) * 180.0 / M_PI;
}

TEST(NormalEstimation, MatchesBruteForcePcaWithKnn) {
  PointCloud cloud = testing::SpherePoints(1500, 1.0, 11);
  NormalOptions opt;
  opt.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  opt.neighborhood.k = 12;
  opt.model = NormalModel::kPlane;
  auto rep = EstimateNormals(cloud, opt);
  ASSERT_TRUE(rep.ok()) << rep.error().ToString();
  EXPECT_EQ(rep->invalid, 0u);
  const auto& pts = cloud.positions();
  for (size_t q = 0; q < pts.size(); q += 37) {
    std::vector<std::pair<float, uint32_t>> all;
    for (uint32_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - pts[q]).squaredNorm(), i});
    std::partial_sort(all.begin(), all.begin() + 12, all.end());
    std::vector<uint32_t> nb;
    for (int i = 0; i < 12; ++i) nb.push_back(all[i].second);
    const LocalPca brute = ComputeLocalPca(pts, nb, pts[q]);
    ASSERT_TRUE(brute.valid);
    EXPECT_LT(AngleDeg(cloud.normals()[q], brute.normal), 1e-2);
    EXPECT_NEAR(cloud.curvature()[q], brute.curvature, 1e-5);
  }
}

TEST(NormalEstimation, NoisyGeoreferencedPlaneWithinOneDegreeAuto) {
  // 9 mm spacing, 5 mm noise: the case where k = 30 fails in PCL. The auto
  // radius targets a 1 degree std. error per axis, so 4 degrees is > 4 sigma.
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  PointCloud cloud = testing::PlaneGrid(120, 120, 0.009, 0.005, 5, origin);
  auto rep = EstimateNormals(cloud);
  ASSERT_TRUE(rep.ok()) << rep.error().ToString();
  EXPECT_NEAR(rep->scale.spacing, 0.009, 0.003);
  EXPECT_NEAR(rep->scale.noise, 0.005, 0.001);
  EXPECT_GT(rep->radius, 0.04);  // far above k = 30's ~28 mm
  size_t within = 0;
  size_t interior = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f p = cloud.positions()[i];
    const Eigen::Vector3f rel = p - cloud.positions()[0];
    if (rel.x() < 0.1f || rel.y() < 0.1f || rel.x() > 0.97f || rel.y() > 0.97f) continue;
    ++interior;
    if (AngleDeg(cloud.normals()[i], Eigen::Vector3f::UnitZ()) < 4.0) ++within;
    EXPECT_GE(cloud.normals()[i].z(), 0.0f);  // oriented up without a viewpoint
  }
  EXPECT_GT(static_cast<double>(within) / interior, 0.99);
}

TEST(NormalEstimation, SphereNormalsRadialAndFaceViewpoint) {
  PointCloud cloud = testing::SpherePoints(20000, 0.5, 2);
  NormalOptions opt;
  opt.viewpoint = Eigen::Vector3d::Zero();  // inside: normals point inwards
  auto rep = EstimateNormals(cloud, opt);
  ASSERT_TRUE(rep.ok());
  double worst = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f radial = cloud.positions()[i].normalized();
    worst = std::max(worst, AngleDeg(cloud.normals()[i], radial));
    EXPECT_LT(cloud.normals()[i].dot(radial), 0.0f);
    EXPECT_LT(cloud.curvature()[i], 0.02f);
  }
  EXPECT_LT(worst, 2.0);
}

TEST(NormalEstimation, DegenerateInputsGiveClearErrors) {
  PointCloud empty;
  auto r = EstimateNormals(empty);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);

  PointCloud line;
  for (int i = 0; i < 100; ++i) line.AddGlobal(Eigen::Vector3d(i * 0.01, 0, 0));
  NormalOptions knn;
  knn.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  knn.neighborhood.k = 10;
  r = EstimateNormals(line, knn);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->invalid, line.size());  // collinear: no plane anywhere
  EXPECT_TRUE(std::isnan(line.normals()[0].x()));

  PointCloud nan_cloud = testing::RandomBox(50, 1.0, 1);
  nan_cloud.positions()[7].y() = std::numeric_limits<float>::quiet_NaN();
  r = EstimateNormals(nan_cloud, knn);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("point 7"), std::string::npos);

  NormalOptions bad;
  bad.neighborhood.mode = NeighborhoodOptions::Mode::kRadius;
  bad.neighborhood.radius = -1;
  r = EstimateNormals(nan_cloud, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("radius"), std::string::npos);
}

TEST(NormalEstimation, CancellationStops) {
  PointCloud cloud = testing::RandomBox(50000, 1.0, 3);
  Progress cancel([](std::string_view, double) { return false; }, std::chrono::milliseconds(0));
  NormalOptions knn;
  knn.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  auto r = EstimateNormals(cloud, knn, cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt

namespace asbuilt {
namespace {

TEST(NormalEstimation, SparsePartsOfAScanStillGetNormals) {
  // A dense patch next to a sparse one (density falls with range in a scan):
  // the cloud-wide radius follows the dense median; the sparse part gets a
  // radius from its own density (or, with that off, falls back to its
  // nearest neighbours) instead of being left without normals.
  PointCloud cloud = testing::PlaneGrid(200, 200, 0.005, 0.0005, 1);
  PointCloud sparse = testing::PlaneGrid(20, 20, 0.05, 0.0005, 2, Eigen::Vector3d(2.0, 0, 0));
  for (size_t i = 0; i < sparse.size(); ++i) cloud.AddGlobal(sparse.GlobalPosition(i));
  auto rep = EstimateNormals(cloud);
  ASSERT_TRUE(rep.ok());
  EXPECT_EQ(rep->invalid, 0u);
  for (size_t i = cloud.size() - sparse.size(); i < cloud.size(); ++i) {
    ASSERT_TRUE(cloud.normals()[i].allFinite());
    EXPECT_GT(std::abs(cloud.normals()[i].z()), 0.99f);
  }
  NormalOptions fixed_radius;
  fixed_radius.neighborhood.adapt_to_local_density = false;
  auto fallback_rep = EstimateNormals(cloud, fixed_radius);
  ASSERT_TRUE(fallback_rep.ok());
  EXPECT_EQ(fallback_rep->invalid, 0u);
  EXPECT_GE(fallback_rep->sparse_fallback, sparse.size());
  NormalOptions strict = fixed_radius;
  strict.neighborhood.sparse_fallback_k = 0;
  auto strict_rep = EstimateNormals(cloud, strict);
  ASSERT_TRUE(strict_rep.ok());
  EXPECT_GE(strict_rep->invalid, sparse.size());
}

}  // namespace
}  // namespace asbuilt

namespace asbuilt {
namespace {

TEST(NormalEstimation, QuadricModelFollowsAPipeSeenFromOneSide) {
  // The front half of a 40 mm-radius pipe, 4 mm spacing, 0.5 mm noise: near
  // the silhouette every neighbourhood is one-sided and the PCA plane tilts.
  PointCloud pipe;
  testing::TestRng rng(8);
  const double r = 0.04;
  for (int i = 0; i < 20000; ++i) {
    const double t = rng.Uniform(-M_PI / 2, M_PI / 2), z = rng.Uniform(0, 0.5);
    const double rr = r + 0.0005 * rng.Normal();
    pipe.AddGlobal({rr * std::cos(t), rr * std::sin(t), z});
  }
  auto median_error = [&](NormalModel model) {
    PointCloud c = pipe;
    NormalOptions opt;
    opt.model = model;
    EXPECT_TRUE(EstimateNormals(c, opt).ok());
    std::vector<double> e;
    for (size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3f p = c.positions()[i];
      if (p.z() < 0.05f || p.z() > 0.45f) continue;  // ends are one-sided along z too
      e.push_back(AngleDeg(c.normals()[i], Eigen::Vector3f(p.x(), p.y(), 0)));
    }
    std::nth_element(e.begin(), e.begin() + e.size() * 9 / 10, e.end());
    return e[e.size() * 9 / 10];  // 90th percentile
  };
  const double plane = median_error(NormalModel::kPlane);
  const double quadric = median_error(NormalModel::kQuadric);
  EXPECT_LT(quadric, 3.0);
  EXPECT_LT(quadric, plane);
}

}  // namespace
}  // namespace asbuilt
