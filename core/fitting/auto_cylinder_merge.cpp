#include "core/fitting/auto_cylinder_merge.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace asbuilt {

namespace {

Eigen::Vector3d MidPoint(const PipeSegment& s) { return AxisPoint(s.cylinder, 0.5 * (s.start + s.end)); }

// Gap between b's extent projected on a's axis and a's extent (0 if they overlap).
double AxialGap(const PipeSegment& a, const PipeSegment& b) {
  const double t0 = AxisParameter(a.cylinder, AxisPoint(b.cylinder, b.start));
  const double t1 = AxisParameter(a.cylinder, AxisPoint(b.cylinder, b.end));
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  return std::max({0.0, lo - a.end, a.start - hi});
}

size_t Root(std::vector<size_t>& parent, size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

bool SamePipe(const PipeSegment& a, const PipeSegment& b, const CoaxialTolerance& tol) {
  if (AxisAngleDeg(a.cylinder.direction, b.cylinder.direction) > tol.max_angle_deg) return false;
  const double r_small = std::min(a.cylinder.radius, b.cylinder.radius);
  const double r_large = std::max(a.cylinder.radius, b.cylinder.radius);
  const double axis_limit = std::max(tol.axis_distance_fraction * r_small, tol.min_axis_distance_m);
  if (DistanceToAxis(a.cylinder, MidPoint(b)) > axis_limit) return false;
  if (DistanceToAxis(b.cylinder, MidPoint(a)) > axis_limit) return false;
  const double radius_limit = std::max(tol.radius_fraction * r_large, tol.min_radius_difference_m);
  if (r_large - r_small > radius_limit) return false;
  return AxialGap(a, b) <= tol.max_gap_m;
}

std::vector<std::vector<size_t>> CoaxialGroups(std::span<const PipeSegment> pieces, const CoaxialTolerance& tol) {
  std::vector<size_t> parent(pieces.size());
  std::iota(parent.begin(), parent.end(), size_t{0});
  for (size_t i = 0; i < pieces.size(); ++i) {
    for (size_t j = i + 1; j < pieces.size(); ++j) {
      if (!SamePipe(pieces[i], pieces[j], tol)) continue;
      const size_t ri = Root(parent, i), rj = Root(parent, j);
      if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
    }
  }
  std::vector<std::vector<size_t>> groups;
  std::vector<long> group_of(pieces.size(), -1);
  for (size_t i = 0; i < pieces.size(); ++i) {
    const size_t r = Root(parent, i);
    if (group_of[r] < 0) {
      group_of[r] = static_cast<long>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<size_t>(group_of[r])].push_back(i);
  }
  return groups;
}

}  // namespace asbuilt
