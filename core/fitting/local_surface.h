// Step 2 of the pick method: a fair local surface around a pick and its
// principal curvatures, at several neighbourhood radii.
//
// Surface model: a least-squares quadric height field
//   h(u, v) = a u^2 + b uv + c v^2 + d u + e v + f
// over the PCA plane of the neighbourhood, centred at the pick. Chosen over
// a thin-plate spline or a B-spline patch because (1) it has exactly the
// second-order freedom that curvature needs and no more, so it cannot
// oscillate (the unfairness the paper's Fig. 4/8 blames for distorted
// osculating circles comes from extra freedom); (2) its coefficient
// covariance sigma^2 (A^T A)^-1 gives the standard error of each curvature,
// so "is this curvature zero?" is a significance test against the measured
// noise instead of a magic number; (3) it is a 6x6 solve (microseconds).
// core/geometry/local_quadric.h fits the same model but hides A^T A, which
// the significance test needs, hence the own fit here.
//
// Multi-scale: radii grow by 1.5x from a base derived from the spacing; a
// scale is "fair" when the residual RMS stays at the noise level (the
// quadric still describes the surface: no edge, no neighbouring object).
// The largest fair scale is used (most points, smallest curvature error);
// the smaller fair ones measure stability.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

// The quadric at one radius, evaluated at the pick.
struct CurvatureFit {
  double radius = 0.0;   // neighbourhood radius used (m; smaller when capped)
  size_t points = 0;
  bool valid = false;    // false: too few points or rank-deficient
  double rms = 0.0;      // residual RMS (m), corrected for the 6 parameters
  // Principal curvatures (1/m), ordered by magnitude |k1| >= |k2|; positive
  // when the surface bends towards `normal` (its concave side).
  double k1 = 0.0, k2 = 0.0;
  double sigma_k1 = 0.0, sigma_k2 = 0.0;  // standard errors from the fit covariance
  Eigen::Vector3d dir1 = Eigen::Vector3d::UnitX();  // unit principal directions
  Eigen::Vector3d dir2 = Eigen::Vector3d::UnitY();  // (dir2: least curvature)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();   // the pick projected onto the quadric
};

struct LocalSurfaceOptions {
  double base_radius = 0.0;  // m; 0 = max(4 x spacing, 3 x noise)
  int scales = 6;            // radii base x 1.5^i, i < scales
  double max_radius = 1.0;   // m, largest radius tried
  int max_points = 1500;     // nearest points per scale (bounds the cost)
  int min_points = 15;       // fewer: that scale is invalid
  double fair_rms_factor = 1.5;  // fair while rms <= factor x noise (+ 0.2 spacing)
  double max_bend = 0.9;         // ... and radius x |k1| <= this (parabola still ~ circle)
  double shrink_bend = 1.3;      // base radius x |k1| above this: retry smaller (thin pipes)
};

struct LocalSurface {
  std::vector<CurvatureFit> fits;  // one per scale tried, increasing radius
  int chosen = -1;                 // index of the largest fair scale, -1 if none
  double noise = 0.0, spacing = 0.0;  // the scale the thresholds came from
  size_t nearest_points = 0;       // points within the smallest radius

  bool has_fit() const { return chosen >= 0; }
  const CurvatureFit& fit() const { return fits[static_cast<size_t>(chosen)]; }
};

// One quadric over the (at most max_points) nearest points within `radius`
// of `pick`. `noise` (> 0) is the floor of the residual sigma used for the
// curvature errors.
CurvatureFit FitCurvatureAt(const KdTree& tree, const Eigen::Vector3d& pick, double radius,
                            double noise, int max_points, int min_points);

// kInvalidArgument for a non-finite pick or scale, or absurd options.
Result<LocalSurface> FitLocalSurface(const KdTree& tree, const Eigen::Vector3d& pick,
                                     const CloudScale& scale, const LocalSurfaceOptions& options = {});

}  // namespace asbuilt
