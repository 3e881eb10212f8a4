// Test-only point sets with known geometry for the fitting tests: analytic
// samples (plane, cylinder seen from one side, sphere, torus) on a jittered
// grid with Gaussian noise along the normal, and random outliers.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/cloud/point_cloud.h"

namespace asbuilt::fitting_testing {

struct SampleSpec {
  double spacing = 0.004;  // m between samples
  double noise = 0.001;    // m, along the normal
  double outliers = 0.0;   // fraction of extra uniform points in the bounds
  uint64_t seed = 1;
};

inline void AddOutliers(std::vector<Eigen::Vector3f>& pts, const SampleSpec& spec, std::mt19937_64& rng) {
  if (pts.empty() || spec.outliers <= 0) return;
  Eigen::AlignedBox3f box;
  for (const auto& p : pts) box.extend(p);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const size_t n = static_cast<size_t>(spec.outliers * static_cast<double>(pts.size()));
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f t(u(rng), u(rng), u(rng));
    pts.push_back(box.min() + t.cwiseProduct(box.max() - box.min()));
  }
}

// Cylinder of radius r around the axis through `point` along unit `dir`,
// angles [a0, a1] around it (0 = `ref`, perpendicular to dir), length L
// centred at point.
inline std::vector<Eigen::Vector3f> CylinderPoints(const Eigen::Vector3d& point, const Eigen::Vector3d& dir,
                                                   double r, double length, double a0, double a1,
                                                   const SampleSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const Eigen::Vector3d x = dir.unitOrthogonal(), y = dir.cross(x);
  std::vector<Eigen::Vector3f> pts;
  const int na = std::max(3, static_cast<int>((a1 - a0) * r / spec.spacing));
  const int nl = std::max(2, static_cast<int>(length / spec.spacing));
  for (int i = 0; i <= nl; ++i)
    for (int j = 0; j <= na; ++j) {
      const double t = -0.5 * length + (i + jitter(rng)) * length / nl;
      const double a = a0 + (j + jitter(rng)) * (a1 - a0) / na;
      const Eigen::Vector3d radial = std::cos(a) * x + std::sin(a) * y;
      pts.push_back((point + t * dir + (r + spec.noise * gauss(rng)) * radial).cast<float>());
    }
  AddOutliers(pts, spec, rng);
  return pts;
}

// Square plane patch of half-size h through `point` with normal n.
inline std::vector<Eigen::Vector3f> PlanePoints(const Eigen::Vector3d& point, const Eigen::Vector3d& n, double h,
                                                const SampleSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const Eigen::Vector3d x = n.unitOrthogonal(), y = n.cross(x);
  std::vector<Eigen::Vector3f> pts;
  const int m = static_cast<int>(2 * h / spec.spacing);
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j) {
      const double u = -h + (i + jitter(rng)) * spec.spacing, v = -h + (j + jitter(rng)) * spec.spacing;
      pts.push_back((point + u * x + v * y + spec.noise * gauss(rng) * n).cast<float>());
    }
  AddOutliers(pts, spec, rng);
  return pts;
}

// Torus around the z axis through `centre`: centre-line radius R, tube
// radius r; the outer half (theta in [-pi/2, pi/2]) over phi in [p0, p1].
inline std::vector<Eigen::Vector3f> TorusPoints(const Eigen::Vector3d& centre, double R, double r, double p0,
                                                double p1, double t0, double t1, const SampleSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Eigen::Vector3f> pts;
  const int np = static_cast<int>((p1 - p0) * (R + r) / spec.spacing);
  const int nt = static_cast<int>((t1 - t0) * r / spec.spacing);
  for (int i = 0; i <= np; ++i)
    for (int j = 0; j <= nt; ++j) {
      const double phi = p0 + i * (p1 - p0) / np, th = t0 + j * (t1 - t0) / nt;
      const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0.0);
      const Eigen::Vector3d n = std::cos(th) * radial + std::sin(th) * Eigen::Vector3d::UnitZ();
      pts.push_back((centre + R * radial + (r + spec.noise * gauss(rng)) * n).cast<float>());
    }
  AddOutliers(pts, spec, rng);
  return pts;
}

inline PointCloud ToCloud(std::vector<Eigen::Vector3f> pts) {
  PointCloud cloud;
  cloud.positions() = std::move(pts);
  return cloud;
}

}  // namespace asbuilt::fitting_testing
