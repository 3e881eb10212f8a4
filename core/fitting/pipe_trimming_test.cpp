#include "core/fitting/pipe_trimming.h"

#include "core/fitting/cylinder_refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

namespace asbuilt {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

const Cylinder kAxis{Vector3d(10.0, 20.0, 3.0), Vector3d(0.6, 0.8, 0.0), 0.05};

// `per_m` points a metre on the surface between t0 and t1 (noise 2 mm).
void AddPiece(PointCloud& cloud, double t0, double t1, int per_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.002);
  const Vector3d u = Vector3d::UnitZ(), v = kAxis.direction.cross(u);
  const int n = static_cast<int>((t1 - t0) * per_m);
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * uni(rng), a = std::numbers::pi * (uni(rng) - 0.5);
    const Vector3d p = AxisPoint(kAxis, t) + (kAxis.radius + g(rng)) * (std::cos(a) * u + std::sin(a) * v);
    cloud.positions().push_back(p.cast<float>());
  }
}

std::vector<uint32_t> All(const PointCloud& cloud) {
  std::vector<uint32_t> idx(cloud.size());
  std::iota(idx.begin(), idx.end(), 0u);
  return idx;
}

TEST(PipeTrimming, SplitsAtLongGapsDropsShortPiecesAndIgnoresLoneInliers) {
  std::mt19937_64 rng(1);
  PointCloud cloud;
  AddPiece(cloud, 0.0, 1.0, 3000, rng);
  AddPiece(cloud, 1.2, 2.0, 3000, rng);   // 0.2 m gap: bridged
  AddPiece(cloud, 2.5, 4.0, 3000, rng);   // 0.5 m gap: a new segment
  AddPiece(cloud, 4.6, 4.63, 3000, rng);  // 3 cm piece: dropped
  const size_t kept = cloud.size() - 90;
  // Stray inliers: one far along the axis, a pair beyond the end, one in the gap.
  for (double t : {9.0, 4.2, 4.21, 2.25}) cloud.positions().push_back((AxisPoint(kAxis, t) + Vector3d(0, 0, 0.05)).cast<float>());

  auto r = TrimCylinder(cloud, All(cloud), kAxis);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->size(), 2u);
  const auto& a = (*r)[0].segment;
  const auto& b = (*r)[1].segment;
  EXPECT_NEAR(a.start, 0.0, 0.005);
  EXPECT_NEAR(a.end, 2.0, 0.005);
  EXPECT_NEAR(b.start, 2.5, 0.005);
  EXPECT_NEAR(b.end, 4.0, 0.005);
  EXPECT_EQ((*r)[0].inliers.size() + (*r)[1].inliers.size(), kept);
  EXPECT_LT(AxisAngleDeg(a.cylinder.direction, kAxis.direction), 1e-9);

  // A lower gap threshold splits at the 0.2 m gap too; min_segment_length 0 keeps the 3 cm piece.
  TrimOptions o;
  o.gap_threshold_m = 0.15;
  o.min_segment_length_m = 0.0;
  r = TrimCylinder(cloud, All(cloud), kAxis, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 4u);
  EXPECT_NEAR((*r)[3].segment.start, 4.6, 0.005);
  EXPECT_NEAR((*r)[3].segment.end, 4.63, 0.005);
}

TEST(PipeTrimming, StopsWhereThePipeRunsIntoAnElbow) {
  // NPS 4 (r 57.15 mm) along x from 0 to 1 m, then a long-radius elbow
  // (R = 152.4 mm) bending up; seen from +y, 2 mm noise.
  const double r = 0.05715, R = 0.1524;
  const Cylinder pipe{Vector3d::Zero(), Vector3d::UnitX(), r};
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.002);
  PointCloud cloud;
  for (int k = 0; k < 6000; ++k) {
    const double phi = kPi * (uni(rng) - 0.5), rr = r + g(rng);
    const Vector3d side(0, std::cos(phi), 0);
    cloud.positions().push_back((Vector3d(uni(rng), 0, 0) + rr * (side + Vector3d(0, 0, std::sin(phi)))).cast<float>());
  }
  for (int k = 0; k < 2400; ++k) {
    const double theta = 0.5 * kPi * uni(rng), phi = kPi * (uni(rng) - 0.5), rr = r + g(rng);
    const Vector3d centre(1.0 + R * std::sin(theta), 0, R * (1 - std::cos(theta)));
    const Vector3d n1(-std::sin(theta), 0, std::cos(theta));
    cloud.positions().push_back((centre + rr * (std::cos(phi) * Vector3d::UnitY() + std::sin(phi) * n1)).cast<float>());
  }
  // The elbow's first centimetres are within 3 sigma of the cylinder.
  const auto inliers = SelectCylinderInliers(cloud, All(cloud), pipe, 0.006);
  double furthest = 0.0;
  for (uint32_t i : inliers) furthest = std::max(furthest, double(cloud.positions()[i].x()));
  EXPECT_GT(furthest, 1.03);
  auto r1 = TrimCylinder(cloud, inliers, pipe);
  ASSERT_TRUE(r1.ok());
  ASSERT_EQ(r1->size(), 1u);
  EXPECT_NEAR((*r1)[0].segment.start, 0.0, 0.005);
  EXPECT_NEAR((*r1)[0].segment.end, 1.0, 0.035);
  EXPECT_LT((*r1)[0].segment.end, furthest - 0.01) << furthest;
}

TEST(PipeTrimming, ReversedDirectionGivesTheSameSegmentsMirrored) {
  std::mt19937_64 rng(2);
  PointCloud cloud;
  AddPiece(cloud, 0.0, 1.5, 2000, rng);
  Cylinder reversed = kAxis;
  reversed.direction = -kAxis.direction;
  auto r = TrimCylinder(cloud, All(cloud), reversed);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_NEAR((*r)[0].segment.start, -1.5, 0.005);
  EXPECT_NEAR((*r)[0].segment.end, 0.0, 0.005);
}

TEST(PipeTrimming, BadInputIsATypedError) {
  std::mt19937_64 rng(3);
  PointCloud cloud;
  AddPiece(cloud, 0.0, 1.0, 500, rng);
  const auto all = All(cloud);
  EXPECT_EQ(TrimCylinder(cloud, {}, kAxis).error().code, ErrorCode::kInvalidData);
  std::vector<uint32_t> out_of_range = {0, 5000};
  EXPECT_EQ(TrimCylinder(cloud, out_of_range, kAxis).error().code, ErrorCode::kInvalidData);
  PointCloud nan = cloud;
  nan.positions()[3].y() = NAN;
  EXPECT_EQ(TrimCylinder(nan, all, kAxis).error().code, ErrorCode::kInvalidData);
  Cylinder bad = kAxis;
  bad.direction = Vector3d::Zero();
  EXPECT_EQ(TrimCylinder(cloud, all, bad).error().code, ErrorCode::kInvalidArgument);
  auto expect_field = [&](TrimOptions o, const std::string& field) {
    auto r = TrimCylinder(cloud, all, kAxis, o);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  TrimOptions o;
  o.gap_threshold_m = 0.0;
  expect_field(o, "gap_threshold");
  o = {};
  o.gap_threshold_m = NAN;
  expect_field(o, "gap_threshold");
  o = {};
  o.min_segment_length_m = -1.0;
  expect_field(o, "min_segment_length");
  o = {};
  o.slice_length_m = 1.0;
  expect_field(o, "slice_length_m");
  // Nothing long enough: no segment, not an error.
  o = {};
  o.min_segment_length_m = 5.0;
  auto r = TrimCylinder(cloud, all, kAxis, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->empty());
}

}  // namespace
}  // namespace asbuilt
