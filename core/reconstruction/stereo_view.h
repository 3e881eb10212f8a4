// One registered photo ready for multi-view stereo: undistorted into a
// pinhole camera (the model's distortion removed by resampling), shrunk to
// a working size, as grey for matching and RGB for colouring the points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "core/reconstruction/colmap_model.h"
#include "core/reconstruction/raster_image.h"

namespace asbuilt::reconstruction {

struct StereoView {
  uint32_t image_id = 0;
  std::string name;
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pinhole, px (COLMAP's pixel-centre convention)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  GrayImage gray;
  RgbImage color;

  Eigen::Vector3d Center() const { return -rotation.transpose() * translation; }
  // The ray through image point (u, v) with z = 1, in the camera frame.
  Eigen::Vector3d Ray(double u, double v) const { return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0); }
  // The world point at depth z (camera z) through (u, v).
  Eigen::Vector3d Unproject(double u, double v, double depth) const {
    return rotation.transpose() * (depth * Ray(u, v) - translation);
  }
  // Image point of a world point and its depth; false behind the camera.
  bool Project(const Eigen::Vector3d& world, Eigen::Vector2d& uv, double& depth) const {
    const Eigen::Vector3d c = rotation * world + translation;
    if (!(c.z() > 1e-9)) return false;
    depth = c.z();
    uv = Eigen::Vector2d(fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy);
    return true;
  }
};

// Resamples `decoded` (the photo, possibly decoded at 1/2^k of the camera's
// size) into a pinhole view whose longer side is at most max_image_size,
// keeping the camera's focal length and principal point (scaled).
// kInvalidArgument for a camera model the projection cannot undistort, an
// image whose aspect differs from its camera's, or max_image_size < 16.
Result<StereoView> UndistortView(const ColmapCamera& camera, const ColmapImage& image, const RgbImage& decoded,
                                 int max_image_size);

}  // namespace asbuilt::reconstruction
