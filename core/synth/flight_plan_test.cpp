#include "core/synth/flight_plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/synth/precast_yard_scene.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

PinholeCamera CameraAt(const FlightPose& pose, const UavCameraOptions& o) {
  auto k = IntrinsicsFor(o);
  EXPECT_TRUE(k.ok());
  return {*k, PoseFromYawPitchRoll(pose.centre, pose.yaw_deg, pose.pitch_deg, pose.roll_deg)};
}

TEST(FlightPlan, OrbitPhotosCircleTheTargetAndLookAtIt) {
  OrbitOptions o;
  o.target = Vector3d(10, 5, 1);
  o.radius_m = 12;
  o.height_m = 9;
  o.count = 16;
  auto plan = OrbitPlan(o);
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->poses.size(), 16u);
  const UavCameraOptions camera;
  for (const FlightPose& pose : plan->poses) {
    const Vector3d d = pose.centre - o.target;
    EXPECT_NEAR(d.head<2>().norm(), 12.0, 1e-9);
    EXPECT_NEAR(d.z(), 9.0, 1e-9);
    EXPECT_NEAR(pose.pitch_deg, -std::atan2(9.0, 12.0) * 180.0 / M_PI, 1e-9);
    // The target lands on the principal point.
    const auto uv = CameraAt(pose, camera).Project(o.target);
    ASSERT_TRUE(uv);
    EXPECT_NEAR((*uv - Vector2d(800, 600)).norm(), 0.0, 1e-6);
  }
  // Evenly spaced: 22.5 degrees between neighbours.
  const Vector3d a = plan->poses[0].centre - o.target, b = plan->poses[1].centre - o.target;
  EXPECT_NEAR(std::acos(a.head<2>().normalized().dot(b.head<2>().normalized())) * 180.0 / M_PI, 22.5, 1e-9);
}

TEST(FlightPlan, NadirFootprintIsTheSensorScaledByHeightOverFocalLength) {
  UavCameraOptions o;  // 13.2 x 9.9 mm, 8.8 mm: 1.5 x 1.125 the height
  const PinholeCamera camera = CameraAt(FlightPose{Vector3d(0, 0, 20), 0.0, -90.0, 0.0, ""}, o);
  auto footprint = FootprintOnPlane(camera, 0.0);
  ASSERT_TRUE(footprint.ok());
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : *footprint) box.extend(p);
  EXPECT_NEAR(box.sizes().x(), 30.0, 1e-9);
  EXPECT_NEAR(box.sizes().y(), 22.5, 1e-9);
  EXPECT_NEAR(FootprintOverlap(*footprint, *footprint), 1.0, 1e-12);
}

// Overlap between photo i and i+1 on each line, and between the first
// photos of neighbouring lines.
void ExpectOverlaps(const FlightPlan& plan, const UavCameraOptions& camera, double plane_z, double forward,
                    double side, double slack) {
  std::vector<std::vector<Vector2d>> footprints;
  for (const FlightPose& pose : plan.poses) {
    auto f = FootprintOnPlane(CameraAt(pose, camera), plane_z);
    ASSERT_TRUE(f.ok());
    footprints.push_back(*f);
  }
  int forward_pairs = 0, side_pairs = 0;
  for (size_t i = 0; i + 1 < plan.poses.size(); ++i) {
    const FlightPose &a = plan.poses[i], &b = plan.poses[i + 1];
    if (a.leg == b.leg) {
      const double overlap = FootprintOverlap(footprints[i], footprints[i + 1]);
      EXPECT_GE(overlap, forward - 1e-6) << i;
      EXPECT_LE(overlap, forward + slack) << i;
      ++forward_pairs;
    }
    for (size_t j = i + 1; j < plan.poses.size(); ++j) {
      // Same along-line position, next line.
      if (std::abs(plan.poses[j].centre.x() - a.centre.x()) < 1e-6 && plan.poses[j].centre.y() > a.centre.y() + 1e-6) {
        const double overlap = FootprintOverlap(footprints[i], footprints[j]);
        EXPECT_GE(overlap, side - 1e-6) << i << " " << j;
        EXPECT_LE(overlap, side + slack) << i << " " << j;
        ++side_pairs;
        break;
      }
    }
  }
  EXPECT_GT(forward_pairs, 5);
  EXPECT_GT(side_pairs, 5);
}

TEST(FlightPlan, GridOverlapsAreWithinTheRequestedRange) {
  GridOptions g;
  g.area = Eigen::AlignedBox2d(Vector2d(0, 0), Vector2d(60, 40));
  g.height_m = 25;
  g.forward_overlap = 0.75;
  g.side_overlap = 0.70;
  const UavCameraOptions camera;
  auto plan = GridPlan(g, camera);
  ASSERT_TRUE(plan.ok());
  // Requested 75 % / 70 %; the photo count rounds up, so a little more, within the 70-80 % band.
  ExpectOverlaps(*plan, camera, 0.0, 0.75, 0.70, 0.05);
  for (const FlightPose& p : plan->poses) {
    EXPECT_NEAR(p.centre.z(), 25.0, 1e-12);
    EXPECT_TRUE(p.centre.x() >= -1e-9 && p.centre.x() <= 60 + 1e-9 && p.centre.y() >= -1e-9 && p.centre.y() <= 40 + 1e-9);
  }
  // Lawnmower: the second line is flown back.
  const auto line2 = std::find_if(plan->poses.begin(), plan->poses.end(),
                                  [](const FlightPose& p) { return p.leg == "grid line 2"; });
  ASSERT_NE(line2, plan->poses.end());
  EXPECT_NEAR(line2->centre.x(), 60.0, 1e-9);
}

TEST(FlightPlan, ObliqueGridWithTurningDroneStillKeepsTheOverlap) {
  GridOptions g;
  g.area = Eigen::AlignedBox2d(Vector2d(-20, -10), Vector2d(40, 35));
  g.reference_z = 1.5;
  g.height_m = 20;
  g.pitch_deg = -70;
  g.yaw_follows_heading = true;
  g.forward_overlap = 0.8;
  g.side_overlap = 0.72;
  const UavCameraOptions camera;
  auto plan = GridPlan(g, camera);
  ASSERT_TRUE(plan.ok());
  // Forward overlap on every line (eastbound and westbound look opposite ways).
  int pairs = 0;
  for (size_t i = 0; i + 1 < plan->poses.size(); ++i) {
    if (plan->poses[i].leg != plan->poses[i + 1].leg) continue;
    auto a = FootprintOnPlane(CameraAt(plan->poses[i], camera), 1.5);
    auto b = FootprintOnPlane(CameraAt(plan->poses[i + 1], camera), 1.5);
    ASSERT_TRUE(a.ok() && b.ok());
    const double overlap = FootprintOverlap(*a, *b);
    EXPECT_GE(overlap, 0.8 - 1e-6) << i;
    EXPECT_LE(overlap, 0.86) << i;
    ++pairs;
  }
  EXPECT_GT(pairs, 5);
}

TEST(FlightPlan, SubjectPlansFrameTheComponent) {
  PrecastYardOptions yard;
  yard.beams = 0;
  yard.bent_caps = 1;
  auto scene = BuildPrecastYard(yard, 4);
  ASSERT_TRUE(scene.ok());
  const Eigen::AlignedBox3d subject = SubjectBounds(*scene);
  EXPECT_GT(subject.sizes().x(), 5.0);
  EXPECT_LT(subject.min().z(), 0.01);  // the ground object is left out: the subject starts on it
  SubjectPlanOptions p;
  p.kind = PlanKind::kCombined;
  p.orbit_count = 12;
  const UavCameraOptions camera;
  auto plan = PlanAroundSubject(*scene, p, camera);
  ASSERT_TRUE(plan.ok());
  ASSERT_GT(plan->poses.size(), 12u);
  // Every corner of the subject's box is in every orbit photo.
  for (size_t i = 0; i < 12; ++i) {
    const PinholeCamera c = CameraAt(plan->poses[i], camera);
    for (int corner = 0; corner < 8; ++corner) {
      const auto uv = c.Project(subject.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
      ASSERT_TRUE(uv);
      EXPECT_TRUE(c.InImage(*uv)) << "photo " << i << " corner " << corner;
    }
  }
  EXPECT_EQ(plan->poses[12].leg.rfind("grid", 0), 0u);
}

TEST(FlightPlan, BadPlansAreRefusedWithTheOptionNamed) {
  OrbitOptions o;
  o.count = 0;
  EXPECT_NE(OrbitPlan(o).error().message.find("count"), std::string::npos);
  o = OrbitOptions{};
  o.radius_m = -1;
  EXPECT_NE(OrbitPlan(o).error().message.find("radius_m"), std::string::npos);
  o = OrbitOptions{};
  o.target = Vector3d(std::nan(""), 0, 0);
  EXPECT_EQ(OrbitPlan(o).error().code, ErrorCode::kInvalidArgument);
  GridOptions g;
  EXPECT_NE(GridPlan(g, UavCameraOptions{}).error().message.find("area"), std::string::npos);  // empty box
  g.area = Eigen::AlignedBox2d(Vector2d(0, 0), Vector2d(10, 10));
  g.forward_overlap = 0.99;
  EXPECT_NE(GridPlan(g, UavCameraOptions{}).error().message.find("forward_overlap"), std::string::npos);
  g.forward_overlap = 0.75;
  g.area = Eigen::AlignedBox2d(Vector2d(0, 0), Vector2d(1e6, 1e6));  // millions of photos
  EXPECT_NE(GridPlan(g, UavCameraOptions{}).error().message.find("100000"), std::string::npos);
  // A camera looking at the horizon has no footprint on the ground.
  auto k = IntrinsicsFor(UavCameraOptions{});
  ASSERT_TRUE(k.ok());
  const PinholeCamera level{*k, PoseFromYawPitchRoll(Vector3d(0, 0, 10), 0.0, 0.0)};
  EXPECT_EQ(FootprintOnPlane(level, 0.0).error().code, ErrorCode::kDegenerate);
}

}  // namespace
}  // namespace asbuilt::synth
