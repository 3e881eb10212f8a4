#include "core/synth/uav_camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asbuilt::synth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

CameraIntrinsics Intrinsics(double k1 = 0.0, double k2 = 0.0) {
  UavCameraOptions o;
  o.width_px = 1000;
  o.height_px = 800;
  o.focal_length_mm = 10.0;
  o.sensor_width_mm = 10.0;  // fx = fy = 1000 px
  o.k1 = k1;
  o.k2 = k2;
  auto k = IntrinsicsFor(o);
  EXPECT_TRUE(k.ok());
  return *k;
}

// Distance from a point to a ray (the ray's line beyond its origin).
double DistanceToRay(const Ray& ray, const Vector3d& p) {
  const Vector3d d = p - ray.origin;
  return (d - d.dot(ray.direction) * ray.direction).norm();
}

TEST(UavCamera, IntrinsicsFromThePhysicalCamera) {
  const CameraIntrinsics k = Intrinsics();
  EXPECT_DOUBLE_EQ(k.fx, 1000.0);
  EXPECT_DOUBLE_EQ(k.fy, 1000.0);
  EXPECT_DOUBLE_EQ(k.cx, 500.0);
  EXPECT_DOUBLE_EQ(k.cy, 400.0);
  UavCameraOptions o;  // 8.8 mm on a 13.2 x 9.9 mm sensor: 24 mm equivalent (CIPA diagonal rule)
  EXPECT_NEAR(o.focal_length_35mm(), 8.8 * std::hypot(36.0, 24.0) / std::hypot(13.2, 9.9), 1e-12);
  EXPECT_EQ(std::lround(o.focal_length_35mm()), 23);
}

TEST(UavCamera, NadirCameraProjectsGroundPointsToTheExpectedPixels) {
  // 10 m above the origin looking down, image top to the north: east is +u,
  // north is -v, and 1 m on the ground is 100 px.
  const PinholeCamera camera{Intrinsics(), PoseFromYawPitchRoll(Vector3d(0, 0, 10), 0.0, -90.0)};
  const auto centre = camera.Project(Vector3d(0, 0, 0));
  const auto east = camera.Project(Vector3d(1, 0, 0));
  const auto north = camera.Project(Vector3d(0, 1, 0));
  ASSERT_TRUE(centre && east && north);
  EXPECT_NEAR((*centre - Vector2d(500, 400)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((*east - Vector2d(600, 400)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((*north - Vector2d(500, 300)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(camera.Project(Vector3d(0, 0, 20)).has_value());  // behind the camera
  EXPECT_NEAR(camera.pose.Centre().z(), 10.0, 1e-12);
}

TEST(UavCamera, RadialDistortionMovesPointsAlongTheRadiusByK1AndK2) {
  const double k1 = -0.08, k2 = 0.01;
  const PinholeCamera camera{Intrinsics(k1, k2), PoseFromYawPitchRoll(Vector3d(0, 0, 10), 0.0, -90.0)};
  // Normalised (0.3, -0.2): r^2 = 0.13, factor 1 + k1 r^2 + k2 r^4.
  const double factor = 1.0 + k1 * 0.13 + k2 * 0.13 * 0.13;
  const auto uv = camera.Project(Vector3d(3.0, 2.0, 0.0));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 500.0 + 1000.0 * 0.3 * factor, 1e-9);
  EXPECT_NEAR(uv->y(), 400.0 - 1000.0 * 0.2 * factor, 1e-9);
  const Vector2d back = Undistort(camera.intrinsics, Distort(camera.intrinsics, Vector2d(0.45, 0.33)));
  EXPECT_NEAR((back - Vector2d(0.45, 0.33)).norm(), 0.0, 1e-12);
}

TEST(UavCamera, PixelRayPassesThroughTheProjectedPointWithAndWithoutDistortion) {
  for (const double k1 : {0.0, -0.1, 0.05}) {
    const PinholeCamera camera{Intrinsics(k1, 0.2 * k1),
                               PoseFromYawPitchRoll(Vector3d(3, -4, 12), 37.0, -52.0, 4.0)};
    for (const Vector3d& p : {Vector3d(3, 5, 0), Vector3d(8, 2, 1.5), Vector3d(-1, 7, 3)}) {
      const auto uv = camera.Project(p);
      ASSERT_TRUE(uv);
      EXPECT_LT(DistanceToRay(camera.PixelRay(uv->x(), uv->y()), p), 1e-9) << "k1 " << k1;
    }
  }
}

TEST(UavCamera, PoseIsARotationAndYawPitchPointTheCamera) {
  const CameraPose east = PoseFromYawPitchRoll(Vector3d(1, 2, 3), 90.0, 0.0);
  EXPECT_NEAR((east.R * east.R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(east.R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((east.R.row(2).transpose() - Vector3d::UnitX()).norm(), 0.0, 1e-12);  // looks east
  EXPECT_NEAR((east.R.row(1).transpose() + Vector3d::UnitZ()).norm(), 0.0, 1e-12);  // image down = down
  EXPECT_NEAR((east.Centre() - Vector3d(1, 2, 3)).norm(), 0.0, 1e-12);
  const auto look = LookAt(Vector3d(0, -10, 10), Vector3d(0, 0, 0));
  ASSERT_TRUE(look.ok());
  EXPECT_NEAR(look->yaw_deg, 0.0, 1e-12);  // north
  EXPECT_NEAR(look->pitch_deg, -45.0, 1e-12);
}

TEST(UavCamera, AbsurdCamerasAreRefused) {
  UavCameraOptions o;
  o.focal_length_mm = 1e-4;  // 179.998 degrees across
  auto wide = IntrinsicsFor(o);
  ASSERT_FALSE(wide.ok());
  EXPECT_EQ(wide.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(wide.error().message.find("field of view"), std::string::npos);
  o.focal_length_mm = 1e5;  // 0.008 degrees
  EXPECT_FALSE(IntrinsicsFor(o).ok());
  o = UavCameraOptions{};
  o.focal_length_mm = std::nan("");
  EXPECT_NE(IntrinsicsFor(o).error().message.find("focal_length_mm"), std::string::npos);
  o = UavCameraOptions{};
  o.width_px = 0;
  EXPECT_NE(IntrinsicsFor(o).error().message.find("width_px"), std::string::npos);
  o = UavCameraOptions{};
  o.k1 = -0.9;  // folds over before the corner
  EXPECT_NE(IntrinsicsFor(o).error().message.find("fold"), std::string::npos);
  EXPECT_EQ(LookAt(Vector3d(1, 1, 1), Vector3d(1, 1, 1)).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::synth
