// The camera of a synthetic UAV photo: a pinhole with optional radial
// distortion, in COLMAP's conventions so that the truth can be compared
// with a COLMAP model directly:
//
// * World frame: the scene's local frame (x east, y north, z up, metres;
//   see uav_image_set.h for how it is tied to the GPS).
// * Pose: x_cam = R * x_world + t (R, t map world to camera); the camera
//   looks along +z_cam, x_cam points right in the image, y_cam down.
//   Centre C = -R^T t.
// * Pixels: the image point (u, v) = (0, 0) is the top-left corner of the
//   top-left pixel, so pixel (col, row) covers [col, col + 1) x [row, row + 1)
//   and its centre is (col + 0.5, row + 0.5) (COLMAP's convention).
// * Distortion: COLMAP's RADIAL model. Normalised point (x, y) = (x_c, y_c) /
//   z_c, r^2 = x^2 + y^2, distorted (x, y) * (1 + k1 r^2 + k2 r^4), then
//   u = fx x_d + cx, v = fy y_d + cy. With k1 = k2 = 0 it is COLMAP's
//   PINHOLE (fx, fy, cx, cy), or SIMPLE_PINHOLE when fx = fy.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/common/error.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

struct CameraIntrinsics {
  int width = 0;  // px
  int height = 0;
  double fx = 0.0, fy = 0.0;  // px
  double cx = 0.0, cy = 0.0;  // px, principal point
  double k1 = 0.0, k2 = 0.0;  // radial distortion (COLMAP RADIAL)

  Eigen::Matrix3d K() const;
  bool has_distortion() const { return k1 != 0.0 || k2 != 0.0; }
};

struct CameraPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d Centre() const { return -R.transpose() * t; }
};

// A pose from the centre and the gimbal angles as a drone reports them:
// yaw clockwise from north (+y) towards east (+x), pitch above the horizon
// (-90 = nadir, image top towards the yaw direction), roll about the
// viewing direction, clockwise as seen from behind the camera. Degrees.
CameraPose PoseFromYawPitchRoll(const Eigen::Vector3d& centre, double yaw_deg, double pitch_deg,
                                double roll_deg = 0.0);

struct YawPitch {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};
// The yaw and pitch that point the camera from `centre` at `target`
// (straight down: pitch -90, yaw 0). kInvalidArgument when they coincide.
Result<YawPitch> LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target);

struct PinholeCamera {
  CameraIntrinsics intrinsics;
  CameraPose pose;

  // The image point of a world point; nullopt when it is behind the camera
  // (z_cam <= 0). The point may fall outside the image.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& world) const;
  // The world ray through image point (u, v), unit direction, from the
  // centre (undistorts first).
  Ray PixelRay(double u, double v) const;
  bool InImage(const Eigen::Vector2d& uv) const;
};

// The physical camera of a photo set (one camera for all photos, square
// pixels). Defaults: a 1 inch survey camera (13.2 mm wide sensor, 8.8 mm
// lens, 74 degrees across) at 1600 x 1200.
struct UavCameraOptions {
  int width_px = 1600;   // [16, 16384]
  int height_px = 1200;  // [16, 16384]
  double focal_length_mm = 8.8;
  double sensor_width_mm = 13.2;  // sensor height = width * height_px / width_px
  double k1 = 0.0, k2 = 0.0;      // radial distortion, |k| <= 1
  std::string make = "AsBuilt";
  std::string model = "SynthCam UAV";

  double sensor_height_mm() const { return sensor_width_mm * height_px / width_px; }
  // The 35 mm equivalent focal length (CIPA DC-008: scaled by the ratio of
  // the 35 mm frame's diagonal, 43.27 mm, to the sensor's diagonal).
  double focal_length_35mm() const;
};

// fx = fy = focal_length_mm / sensor_width_mm * width_px, principal point
// at the image centre. kInvalidArgument naming the option for a size out
// of range, a focal length or sensor width that is not positive and
// finite, a field of view over 170 degrees or under 0.1 degree ("absurd
// focal length"), distortion beyond 1 or one that folds the image over
// (the distorted radius must grow up to the image corner).
Result<CameraIntrinsics> IntrinsicsFor(const UavCameraOptions& options);

// Normalised image coordinates, with and without the radial distortion.
Eigen::Vector2d Distort(const CameraIntrinsics& k, const Eigen::Vector2d& undistorted);
// Inverse of Distort by fixed-point iteration (converges for the moderate
// distortion of survey lenses: |k1| r^2 well under 1 within the image).
Eigen::Vector2d Undistort(const CameraIntrinsics& k, const Eigen::Vector2d& distorted);

}  // namespace asbuilt::synth
