// Test-only: views of a textured plane rendered analytically (each pixel's
// ray cut with the plane, a smooth value-noise texture there), so depth and
// normal are known exactly at every pixel.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "core/reconstruction/depth_fusion.h"
#include "core/reconstruction/stereo_view.h"

namespace asbuilt::reconstruction::testing {

// z = slope_x x + slope_y y.
struct TexturedPlane {
  double slope_x = 0.2;
  double slope_y = 0.1;

  Eigen::Vector3d Normal() const { return Eigen::Vector3d(-slope_x, -slope_y, 1.0).normalized(); }
  double Height(double x, double y) const { return slope_x * x + slope_y * y; }

  static double Lattice(int64_t i, int64_t j, uint64_t salt) {
    uint64_t h = static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ salt;
    h ^= h >> 33, h *= 0xff51afd7ed558ccdull, h ^= h >> 33;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  }
  static double ValueNoise(double x, double y, double cell, uint64_t salt) {
    const double u = x / cell, v = y / cell;
    const int64_t i = static_cast<int64_t>(std::floor(u)), j = static_cast<int64_t>(std::floor(v));
    double fu = u - i, fv = v - j;
    fu = fu * fu * (3 - 2 * fu), fv = fv * fv * (3 - 2 * fv);
    const double a = Lattice(i, j, salt), b = Lattice(i + 1, j, salt), c = Lattice(i, j + 1, salt),
                 d = Lattice(i + 1, j + 1, salt);
    return (a + fu * (b - a)) + fv * ((c + fu * (d - c)) - (a + fu * (b - a)));
  }
  double Texture(const Eigen::Vector3d& p) const {
    return 0.6 * ValueNoise(p.x(), p.y(), 0.25, 1) + 0.4 * ValueNoise(p.x(), p.y(), 0.6, 2);
  }
  // Where the ray from `origin` along `dir` meets the plane (t > 0).
  bool Hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, Eigen::Vector3d& hit) const {
    const Eigen::Vector3d n(-slope_x, -slope_y, 1.0);
    const double denom = n.dot(dir);
    if (std::abs(denom) < 1e-12) return false;
    const double t = -n.dot(origin) / denom;
    if (t <= 0) return false;
    hit = origin + t * dir;
    return true;
  }
};

// A camera at `centre` looking at `target` (up is +y in the world).
inline StereoView RenderPlaneView(const TexturedPlane& plane, uint32_t id, const Eigen::Vector3d& centre,
                                  const Eigen::Vector3d& target, int width = 160, int height = 120,
                                  double focal = 150.0) {
  StereoView view;
  view.image_id = id;
  view.name = "view" + std::to_string(id);
  view.width = width, view.height = height;
  view.fx = view.fy = focal;
  view.cx = width / 2.0, view.cy = height / 2.0;
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized() * -1.0;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose(), r.row(1) = y.transpose(), r.row(2) = z.transpose();
  view.rotation = r;
  view.translation = -(r * centre);
  view.color.width = width, view.color.height = height;
  view.color.pixels.assign(static_cast<size_t>(width) * height * 3, 0);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector3d dir = r.transpose() * view.Ray(col + 0.5, row + 0.5);
      Eigen::Vector3d hit;
      double value = 0.0;
      if (plane.Hit(centre, dir, hit)) value = plane.Texture(hit);
      uint8_t* px = view.color.pixels.data() + 3 * (static_cast<size_t>(row) * width + col);
      px[0] = px[1] = px[2] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(value, 0.0, 1.0)));
    }
  }
  view.gray = ToGray(view.color);
  return view;
}

// The exact depth (camera z) of the plane at a pixel.
inline double TrueDepth(const TexturedPlane& plane, const StereoView& view, int col, int row) {
  const Eigen::Vector3d dir = view.rotation.transpose() * view.Ray(col + 0.5, row + 0.5);
  Eigen::Vector3d hit;
  if (!plane.Hit(view.Center(), dir, hit)) return 0.0;
  return (view.rotation * hit + view.translation).z();
}

// The exact depth map (normals included) of a view.
inline DepthMap TrueDepthMap(const TexturedPlane& plane, const StereoView& view) {
  DepthMap map;
  map.width = view.width, map.height = view.height;
  const size_t n = static_cast<size_t>(view.width) * view.height;
  map.depth.assign(n, 0.0f);
  map.normal.assign(n, (view.rotation * plane.Normal()).cast<float>());
  map.cost.assign(n, 0.0f);
  for (int row = 0; row < view.height; ++row) {
    for (int col = 0; col < view.width; ++col) {
      map.depth[static_cast<size_t>(row) * view.width + col] = static_cast<float>(TrueDepth(plane, view, col, row));
    }
  }
  return map;
}

// The plane's distance to a point.
inline double DistanceToPlane(const TexturedPlane& plane, const Eigen::Vector3d& p) {
  return std::abs(plane.Normal().dot(p - Eigen::Vector3d(0, 0, 0)));
}

}  // namespace asbuilt::reconstruction::testing
