// Least-squares and RANSAC planes with the uncertainty of the fit, for the
// ground plane of the dual-seed extraction and the faces of a measured
// component (core/measurement).
//
// The uncertainty model: N points with residual RMS sigma spread with
// variances l1 >= l2 along the plane's principal in-plane axes e1, e2. The
// least-squares plane's offset at the centroid has standard deviation
// sigma / sqrt(N), and its normal tilts towards e_k with standard deviation
// sigma / sqrt(N l_k) (radians), the three independent. Dimensions that are
// functions of several planes propagate these (measurement/uncertainty.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/error.h"

namespace asbuilt {

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit
  double d = 0.0;                                    // normal . x + d = 0
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis1 = Eigen::Vector3d::UnitX();  // in-plane principal axes, spread1 >= spread2
  Eigen::Vector3d axis2 = Eigen::Vector3d::UnitY();
  double spread1 = 0.0, spread2 = 0.0;  // variances of the points along axis1 / axis2 (m^2)
  double rms = 0.0;                     // residual RMS (m)
  size_t points = 0;

  double Distance(const Eigen::Vector3d& x) const { return normal.dot(x) + d; }
  double offset_sigma() const;   // m, at the centroid
  double tilt1_sigma() const;    // rad, of the normal towards axis1
  double tilt2_sigma() const;    // rad, towards axis2
  // The same plane with its normal reversed.
  PlaneFit Flipped() const;
};

// The least-squares plane of points[indices] (all points when indices is
// empty), accumulated in double around the first point. kDegenerate for
// fewer than 3 points or collinear/coincident ones.
Result<PlaneFit> FitPlaneLeastSquares(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices = {});

struct PlaneRansacOptions {
  double threshold = 0.02;   // m; inlier distance, > 0
  int iterations = 300;      // random triples; >= 1
  size_t max_scored = 20000; // points a hypothesis is scored on (evenly strided); >= 100
  int refits = 3;            // least-squares refits on the inliers after the best hypothesis
  uint64_t seed = 1;         // fixed: the same input gives the same plane
};

struct PlaneRansacResult {
  PlaneFit plane;                 // least-squares plane of the inliers
  std::vector<uint32_t> inliers;  // indices into points, ascending
};

// RANSAC over points[indices] (all when empty), then least-squares refits.
// kInvalidArgument for bad options, kDegenerate for fewer than 3 points or
// no plane with 3 inliers.
Result<PlaneRansacResult> FitPlaneRansac(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                                         const PlaneRansacOptions& options);

}  // namespace asbuilt
