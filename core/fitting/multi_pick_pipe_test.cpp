#include "core/fitting/multi_pick_pipe.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/fitting/fitting_test_scenes.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using fitting_testing::CylinderPoints;
using fitting_testing::SampleSpec;

constexpr double kPi = std::numbers::pi;

// The band of a pick: points within half_width of the plane at `centre`
// normal to `axis` and within 2 cm of the surface.
std::vector<uint32_t> Band(const PointCloud& cloud, const Cylinder& truth, const Vector3d& centre, double half_width) {
  std::vector<uint32_t> band;
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    const Vector3d p = cloud.positions()[i].cast<double>();
    if (std::abs((p - centre).dot(truth.direction)) <= half_width &&
        std::abs(SignedSurfaceDistance(truth, p)) < 0.02) {
      band.push_back(i);
    }
  }
  return band;
}

// A pick's section as a per-pick fit would give it: a few mm and a degree off.
PickSection Pick(const PointCloud& cloud, const Cylinder& truth, double t, double dr, double tilt_deg) {
  const Vector3d centre = AxisPoint(truth, t);
  const Vector3d side = truth.direction.unitOrthogonal();
  Cylinder s{centre + 0.003 * side,
             (truth.direction + std::tan(tilt_deg * kPi / 180) * side.cross(truth.direction)).normalized(),
             truth.radius + dr};
  return {s, Band(cloud, truth, centre, 0.025)};
}

PointCloud Merge(std::vector<std::vector<Eigen::Vector3f>> parts) {
  PointCloud cloud;
  for (auto& p : parts) cloud.positions().insert(cloud.positions().end(), p.begin(), p.end());
  return cloud;
}

SampleSpec Spec(uint64_t seed) {
  SampleSpec s;
  s.spacing = 0.006;
  s.noise = 0.002;
  s.outliers = 0.05;
  s.seed = seed;
  return s;
}

TEST(MultiPickPipe, TwoPicksOnOnePipeGiveOneRefinedPipeGrownAlongItsLength) {
  const Cylinder truth{Vector3d(1, 2, 3), Vector3d(1, 0.1, 0.02).normalized(), 0.0572};
  PointCloud cloud = Merge({CylinderPoints(truth.point, truth.direction, truth.radius, 3.0, 0.0, kPi, Spec(1))});
  const PickSection picks[] = {Pick(cloud, truth, -0.8, 0.003, 1.0), Pick(cloud, truth, 0.6, -0.002, -1.5)};
  auto r = FitMultiPickPipe(cloud, picks, {});
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_TRUE(r->verdict.confident) << r->verdict.reason;
  EXPECT_NEAR(r->fit.cylinder.radius, truth.radius, 0.0005);
  EXPECT_LT(AxisAngleDeg(r->fit.cylinder.direction, truth.direction), 0.1);
  EXPECT_LT(DistanceToAxis(truth, r->fit.cylinder.point), 0.001);
  // Grown from two 5 cm bands to the whole 3 m.
  double lo = 1e9, hi = -1e9;
  for (uint32_t i : r->fit.inliers) {
    const double t = AxisParameter(truth, cloud.positions()[i].cast<double>());
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  EXPECT_NEAR(lo, -1.5, 0.02);
  EXPECT_NEAR(hi, 1.5, 0.02);
  // The initial common cylinder lies between the picks' estimates.
  EXPECT_NEAR(r->initial.radius, truth.radius + 0.0005, 1e-9);

  // One pick alone also grows to the whole pipe.
  auto one = FitMultiPickPipe(cloud, std::span(picks, 1), {});
  ASSERT_TRUE(one.ok());
  ASSERT_TRUE(one->verdict.confident) << one->verdict.reason;
  EXPECT_NEAR(one->fit.cylinder.radius, truth.radius, 0.0005);
  EXPECT_LT(AxisAngleDeg(one->fit.cylinder.direction, truth.direction), 0.1);
}

TEST(MultiPickPipe, GrowthStopsAtAGapLongerThanTheThreshold) {
  const Cylinder truth{Vector3d(0, 0, 0), Vector3d(1, 0, 0), 0.0445};
  // Two pieces of the same pipe, 0.5 m apart: the second is not connected.
  PointCloud cloud = Merge({CylinderPoints(Vector3d(0, 0, 0), truth.direction, truth.radius, 2.0, 0.0, kPi, Spec(2)),
                            CylinderPoints(Vector3d(2.0, 0, 0), truth.direction, truth.radius, 1.0, 0.0, kPi, Spec(3))});
  const PickSection picks[] = {Pick(cloud, truth, 0.0, 0.002, 0.5)};
  auto r = FitMultiPickPipe(cloud, picks, {});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->verdict.confident) << r->verdict.reason;
  for (uint32_t i : r->fit.inliers) EXPECT_LT(cloud.positions()[i].x(), 1.1f);
  MultiPickOptions wide;
  wide.gap_threshold_m = 0.6;
  r = FitMultiPickPipe(cloud, picks, {}, wide);
  ASSERT_TRUE(r.ok());
  float max_x = -1e9f;
  for (uint32_t i : r->fit.inliers) max_x = std::max(max_x, cloud.positions()[i].x());
  EXPECT_GT(max_x, 2.4f);
}

TEST(MultiPickPipe, InconsistentPicksGiveAVerdictNamingTheProblem) {
  const Cylinder a{Vector3d(0, 0, 0), Vector3d(1, 0, 0), 0.05};
  const Cylinder b{Vector3d(0, 0.15, 0), Vector3d(1, 0, 0), 0.05};        // parallel neighbour
  const Cylinder c{Vector3d(3.0, 0, 0), Vector3d(1, 0, 0), 0.0842};       // coaxial, larger
  const Cylinder d{Vector3d(-2.0, 0.0, 1.0), Vector3d(0, 0, 1), 0.05};    // vertical (beyond an elbow)
  const Cylinder e{Vector3d(0, 0.6, 0), Vector3d(1, 0, 0), 0.05};        // parallel, far
  PointCloud cloud = Merge({CylinderPoints(a.point, a.direction, a.radius, 2.0, 0, kPi, Spec(4)),
                            CylinderPoints(b.point, b.direction, b.radius, 2.0, 0, kPi, Spec(5)),
                            CylinderPoints(c.point, c.direction, c.radius, 2.0, 0, kPi, Spec(6)),
                            CylinderPoints(d.point, d.direction, d.radius, 1.0, 0, kPi, Spec(7)),
                            CylinderPoints(e.point, e.direction, e.radius, 4.0, 0, kPi, Spec(8))});
  auto verdict = [&](std::vector<PickSection> picks) {
    auto r = FitMultiPickPipe(cloud, picks, {});
    EXPECT_TRUE(r.ok());
    return r.ok() ? r->verdict : FitVerdict{};
  };
  FitVerdict v = verdict({Pick(cloud, a, 0.2, 0, 0), Pick(cloud, b, 0.3, 0, 0)});
  EXPECT_TRUE(v.refused());
  EXPECT_NE(v.reason.find("picks on different pipes"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("from the common axis"), std::string::npos) << v.reason;

  v = verdict({Pick(cloud, a, 0.2, 0, 0), Pick(cloud, c, 0.0, 0, 0)});
  EXPECT_TRUE(v.refused());
  EXPECT_NE(v.reason.find("radii 50.0 and 84.2 mm"), std::string::npos) << v.reason;

  v = verdict({Pick(cloud, a, 0.2, 0, 0), Pick(cloud, d, 0.0, 0, 0)});
  EXPECT_TRUE(v.refused());
  EXPECT_NE(v.reason.find("disagree on the axis direction"), std::string::npos) << v.reason;

  v = verdict({Pick(cloud, a, -0.8, 0, 0), Pick(cloud, e, 1.5, 0, 0)});
  EXPECT_TRUE(v.refused());
  EXPECT_NE(v.reason.find("not on one straight pipe"), std::string::npos) << v.reason;

  // The consistent pair still fits.
  v = verdict({Pick(cloud, a, -0.5, 0.002, 0.5), Pick(cloud, a, 0.6, -0.001, 0.3)});
  EXPECT_TRUE(v.confident) << v.reason;
}

TEST(MultiPickPipe, PicksOnAWallAreRefused) {
  PointCloud cloud;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.002);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) cloud.positions().push_back(Eigen::Vector3f(0.01f * i, 0.01f * j, float(g(rng))));
  // Someone claims a 0.3 m pipe lying on the wall.
  const Cylinder claimed{Vector3d(1, 1, -0.3), Vector3d(1, 0, 0), 0.3};
  PickSection pick{claimed, {}};
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    if (std::abs(cloud.positions()[i].x() - 1.0f) < 0.025f) pick.band.push_back(i);
  }
  auto r = FitMultiPickPipe(cloud, std::span(&pick, 1), {});
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_TRUE(r->verdict.refused()) << r->verdict.reason;
}

TEST(MultiPickPipe, BadInputIsATypedError) {
  PointCloud cloud = Merge({CylinderPoints(Vector3d::Zero(), Vector3d::UnitX(), 0.05, 1.0, 0, kPi, Spec(9))});
  EXPECT_EQ(FitMultiPickPipe(cloud, {}, {}).error().code, ErrorCode::kInvalidArgument);
  PickSection nan{{Vector3d(NAN, 0, 0), Vector3d::UnitX(), 0.05}, {}};
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&nan, 1), {}).error().code, ErrorCode::kInvalidArgument);
  PickSection zero{{Vector3d::Zero(), Vector3d::Zero(), 0.05}, {}};
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&zero, 1), {}).error().code, ErrorCode::kInvalidArgument);
  PickSection no_radius{{Vector3d::Zero(), Vector3d::UnitX(), 0.0}, {}};
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&no_radius, 1), {}).error().code, ErrorCode::kInvalidArgument);
  PickSection bad_band{{Vector3d::Zero(), Vector3d::UnitX(), 0.05}, {0, 1, 99999999}};
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&bad_band, 1), {}).error().code, ErrorCode::kInvalidData);
  PickSection ok{{Vector3d::Zero(), Vector3d::UnitX(), 0.05}, {0, 1}};
  const uint32_t bad_region[] = {99999999};
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&ok, 1), bad_region).error().code, ErrorCode::kInvalidData);
  MultiPickOptions o;
  o.max_angle_deg = 0;
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&ok, 1), {}, o).error().code, ErrorCode::kInvalidArgument);
  o = {};
  o.gap_threshold_m = -1;
  EXPECT_EQ(FitMultiPickPipe(cloud, std::span(&ok, 1), {}, o).error().code, ErrorCode::kInvalidArgument);
  // An empty cloud: nothing to grow, a verdict.
  PointCloud empty;
  PickSection lone{{Vector3d::Zero(), Vector3d::UnitX(), 0.05}, {}};
  auto r = FitMultiPickPipe(empty, std::span(&lone, 1), {});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->verdict.refused());
}

}  // namespace
}  // namespace asbuilt
