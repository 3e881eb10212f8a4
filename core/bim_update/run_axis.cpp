#include "core/bim_update/run_axis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace asbuilt::bim {

RunAxis FitRunAxis(std::span<const AsBuiltSegment> segments, std::span<const int> pieces,
                   const Eigen::Vector3d& reference) {
  RunAxis axis;
  // The line through the pieces: each piece's axis counts as its two end
  // points weighted by its inliers, and its direction (sign-aligned) by
  // inliers x length, so a long well-seen piece dominates a sliver.
  double weight_sum = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_sum = Eigen::Vector3d::Zero();
  double confidence = 0.0;
  const Eigen::Vector3d ref = reference.norm() > 0 ? reference.normalized() : Eigen::Vector3d::UnitX();
  for (int i : pieces) {
    const AsBuiltSegment& s = segments[static_cast<size_t>(i)];
    const double w = static_cast<double>(std::max<int64_t>(s.inliers, 1));
    centroid += w * 0.5 * (s.start + s.end);
    Eigen::Vector3d d = s.end - s.start;
    if (d.dot(ref) < 0) d = -d;
    dir_sum += w * d;
    weight_sum += w;
    confidence += w * s.confidence;
  }
  axis.point = centroid / weight_sum;
  axis.direction = dir_sum.norm() > 0 ? dir_sum.normalized() : ref;
  axis.confidence = confidence / weight_sum;
  axis.t_min = std::numeric_limits<double>::infinity();
  axis.t_max = -std::numeric_limits<double>::infinity();
  for (int i : pieces) {
    const AsBuiltSegment& s = segments[static_cast<size_t>(i)];
    for (const Eigen::Vector3d& e : {s.start, s.end}) {
      axis.t_min = std::min(axis.t_min, axis.Param(e));
      axis.t_max = std::max(axis.t_max, axis.Param(e));
    }
  }
  return axis;
}

Eigen::Vector3d LinesMidpoint(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                              const Eigen::Vector3d& q, const Eigen::Vector3d& v, double* s,
                              double* t) {
  const Eigen::Vector3d w = p - q;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
  const double den = a * c - b * b;
  double ss = 0.0, tt = 0.0;
  if (den > 1e-12 * a * c) {
    ss = (b * e - c * d) / den;
    tt = (a * e - b * d) / den;
  } else {
    tt = e / c;  // parallel: q's foot, the first line at its nearest point
    ss = (q + tt * v - p).dot(u) / a;
  }
  if (s) *s = ss;
  if (t) *t = tt;
  return 0.5 * ((p + ss * u) + (q + tt * v));
}

}  // namespace asbuilt::bim
