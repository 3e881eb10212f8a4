#include "core/synth/uav_camera.h"

#include <cmath>
#include <numbers>
#include <string>

namespace asbuilt::synth {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Status Check(bool ok, const std::string& what) {
  if (ok) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument, "uav camera: " + what);
}

// Distorted radius factor 1 + k1 r^2 + k2 r^4 must keep growing r * f(r)
// up to the corner, else two image points map to one ray.
bool MonotoneDistortion(double k1, double k2, double r_max) {
  constexpr int kSteps = 200;
  double previous = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double r = r_max * i / kSteps, r2 = r * r;
    const double rd = r * (1.0 + k1 * r2 + k2 * r2 * r2);
    if (rd <= previous) return false;
    previous = rd;
  }
  return true;
}

}  // namespace

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

double UavCameraOptions::focal_length_35mm() const {
  const double diagonal = std::hypot(sensor_width_mm, sensor_height_mm());
  return focal_length_mm * std::hypot(36.0, 24.0) / diagonal;
}

Result<CameraIntrinsics> IntrinsicsFor(const UavCameraOptions& o) {
  for (const Status& s : {
           Check(o.width_px >= 16 && o.width_px <= 16384, "width_px must be in [16, 16384]"),
           Check(o.height_px >= 16 && o.height_px <= 16384, "height_px must be in [16, 16384]"),
           Check(std::isfinite(o.focal_length_mm) && o.focal_length_mm > 0.0,
                 "focal_length_mm must be positive and finite"),
           Check(std::isfinite(o.sensor_width_mm) && o.sensor_width_mm > 0.0,
                 "sensor_width_mm must be positive and finite"),
           Check(std::isfinite(o.k1) && std::isfinite(o.k2) && std::abs(o.k1) <= 1.0 && std::abs(o.k2) <= 1.0,
                 "k1 and k2 must be in [-1, 1]"),
       }) {
    if (!s.ok()) return s.error();
  }
  const double fov_deg = 2.0 * std::atan(0.5 * o.sensor_width_mm / o.focal_length_mm) / kDegToRad;
  if (fov_deg > 170.0 || fov_deg < 0.1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "uav camera: focal_length_mm " + std::to_string(o.focal_length_mm) + " with sensor_width_mm " +
                         std::to_string(o.sensor_width_mm) + " gives a field of view of " +
                         std::to_string(fov_deg) + " degrees, outside [0.1, 170]");
  }
  CameraIntrinsics k;
  k.width = o.width_px;
  k.height = o.height_px;
  k.fx = k.fy = o.focal_length_mm / o.sensor_width_mm * o.width_px;
  k.cx = 0.5 * o.width_px;
  k.cy = 0.5 * o.height_px;
  k.k1 = o.k1;
  k.k2 = o.k2;
  const double r_corner = std::hypot(k.cx / k.fx, k.cy / k.fy);
  // The undistorted radius of the corner is below r_corner for barrel
  // distortion; check a margin beyond it.
  if (!MonotoneDistortion(k.k1, k.k2, 1.5 * r_corner)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "uav camera: k1 " + std::to_string(o.k1) + ", k2 " + std::to_string(o.k2) +
                         " fold the image over before its corners");
  }
  return k;
}

CameraPose PoseFromYawPitchRoll(const Eigen::Vector3d& centre, double yaw_deg, double pitch_deg, double roll_deg) {
  const double yaw = yaw_deg * kDegToRad, pitch = pitch_deg * kDegToRad, roll = roll_deg * kDegToRad;
  const Eigen::Vector3d forward(std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch), std::sin(pitch));
  // Right of the heading, horizontal; down = forward x right keeps x, y, z right-handed.
  const Eigen::Vector3d right0(std::cos(yaw), -std::sin(yaw), 0.0);
  const Eigen::Vector3d down0 = forward.cross(right0);
  const Eigen::Vector3d right = std::cos(roll) * right0 + std::sin(roll) * down0;
  const Eigen::Vector3d down = forward.cross(right);
  CameraPose pose;
  pose.R.row(0) = right.transpose();
  pose.R.row(1) = down.transpose();
  pose.R.row(2) = forward.transpose();
  pose.t = -pose.R * centre;
  return pose;
}

Result<YawPitch> LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = target - centre;
  if (!d.allFinite() || d.norm() < 1e-9) {
    return MakeError(ErrorCode::kInvalidArgument, "look-at: the camera centre is on the target");
  }
  const double horizontal = std::hypot(d.x(), d.y());
  YawPitch yp;
  yp.pitch_deg = std::atan2(d.z(), horizontal) / kDegToRad;
  yp.yaw_deg = horizontal < 1e-12 * d.norm() ? 0.0 : std::atan2(d.x(), d.y()) / kDegToRad;
  return yp;
}

Eigen::Vector2d Distort(const CameraIntrinsics& k, const Eigen::Vector2d& p) {
  if (!k.has_distortion()) return p;
  const double r2 = p.squaredNorm();
  return p * (1.0 + k.k1 * r2 + k.k2 * r2 * r2);
}

Eigen::Vector2d Undistort(const CameraIntrinsics& k, const Eigen::Vector2d& distorted) {
  if (!k.has_distortion()) return distorted;
  // Newton on the radius: rd = r (1 + k1 r^2 + k2 r^4), direction unchanged.
  const double rd = distorted.norm();
  if (rd == 0.0) return distorted;
  double r = rd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = r * r;
    const double f = r * (1.0 + k.k1 * r2 + k.k2 * r2 * r2) - rd;
    const double df = 1.0 + 3.0 * k.k1 * r2 + 5.0 * k.k2 * r2 * r2;
    const double step = f / df;
    r -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return distorted * (r / rd);
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = pose.R * world + pose.t;
  if (!(c.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d d = Distort(intrinsics, Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()));
  return Eigen::Vector2d(intrinsics.fx * d.x() + intrinsics.cx, intrinsics.fy * d.y() + intrinsics.cy);
}

Ray PinholeCamera::PixelRay(double u, double v) const {
  const Eigen::Vector2d d((u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy);
  const Eigen::Vector2d n = Undistort(intrinsics, d);
  Ray ray;
  ray.origin = pose.Centre();
  ray.direction = (pose.R.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  return ray;
}

bool PinholeCamera::InImage(const Eigen::Vector2d& uv) const {
  return uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < intrinsics.width && uv.y() < intrinsics.height;
}

}  // namespace asbuilt::synth
