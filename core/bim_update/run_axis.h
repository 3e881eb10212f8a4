// One straight run's axis from the as-built pieces matched to one design
// segment: occlusion splits a pipe into pieces, and the pieces' axes agree
// to the fit's precision, so their inlier-weighted line is the run's axis
// and their extreme projections its seen extent.
#pragma once

#include <Eigen/Core>
#include <span>

#include "core/bim/as_built_model.h"

namespace asbuilt::bim {

struct RunAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the line (inlier-weighted centroid)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, oriented like `reference`
  double t_min = 0.0;  // seen extent along the line from `point`
  double t_max = 0.0;
  double confidence = 0.0;  // inlier-weighted mean of the pieces'

  Eigen::Vector3d At(double t) const { return point + t * direction; }
  double Param(const Eigen::Vector3d& x) const { return (x - point).dot(direction); }
};

// `pieces` index `segments`; must not be empty. `reference` orients the
// direction (the design segment's start -> end).
RunAxis FitRunAxis(std::span<const AsBuiltSegment> segments, std::span<const int> pieces,
                   const Eigen::Vector3d& reference);

// Closest points of two lines (p + s u, q + t v); for parallel lines p's
// foot on the second. Returns their mid point and sets s, t.
Eigen::Vector3d LinesMidpoint(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                              const Eigen::Vector3d& q, const Eigen::Vector3d& v, double* s,
                              double* t);

}  // namespace asbuilt::bim
