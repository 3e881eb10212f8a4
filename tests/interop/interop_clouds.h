// Shared by the interop tests: PCL console quiet, conversions between our
// cloud and PCL/Open3D ones.
#pragma once

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <open3d/geometry/PointCloud.h>

#include <cstring>

#include "core/cloud/point_cloud.h"

namespace asbuilt::interop {

// PCL prints a warning for every field its point type lacks (our label,
// object_id, extras): expected here, so keep only errors.
inline void QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ERROR); }

inline uint32_t PackedRgb(const pcl::PointXYZRGBNormal& p) {
  uint32_t bits;
  std::memcpy(&bits, &p.rgb, 4);
  return bits & 0x00FFFFFF;
}

inline uint32_t PackedRgb(const Rgb16& c) {
  return (uint32_t{static_cast<uint32_t>(c.r / 257)} << 16) | (uint32_t{static_cast<uint32_t>(c.g / 257)} << 8) |
         uint32_t{static_cast<uint32_t>(c.b / 257)};
}

// A PCL cloud with every point type field set, unorganized.
inline pcl::PointCloud<pcl::PointXYZRGBNormal> MakePclCloud(size_t n) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> cloud;
  for (size_t i = 0; i < n; ++i) {
    pcl::PointXYZRGBNormal p;
    p.x = 0.001f * static_cast<float>(i) - 3.0f;
    p.y = 1.5f + 0.37f * static_cast<float>(i % 11);
    p.z = 100.25f - 0.013f * static_cast<float>(i);
    p.r = static_cast<uint8_t>(i * 7);
    p.g = static_cast<uint8_t>(255 - i);
    p.b = static_cast<uint8_t>(i * 3);
    p.a = 255;
    p.normal_x = 0.0f;
    p.normal_y = 0.6f;
    p.normal_z = 0.8f;
    p.curvature = 0.001f * static_cast<float>(i % 17);
    cloud.push_back(p);
  }
  return cloud;
}

inline open3d::geometry::PointCloud MakeOpen3dCloud(size_t n) {
  open3d::geometry::PointCloud cloud;
  for (size_t i = 0; i < n; ++i) {
    cloud.points_.emplace_back(0.25 * static_cast<double>(i), -1.0 + 0.5 * static_cast<double>(i % 13), 7.0);
    cloud.normals_.emplace_back(0.0, 0.0, 1.0);
    cloud.colors_.emplace_back(static_cast<double>(i % 256) / 255.0, 0.5, 1.0);
  }
  return cloud;
}

}  // namespace asbuilt::interop
