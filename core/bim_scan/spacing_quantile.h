// A quantile of the local point spacing, for DBSCAN's eps: CloudScale's
// median spacing is that of the dense parts near a station, while eps must
// also hold min_points neighbours on the far, sparse surfaces (a duct 3 m
// from the only station that sees it shattered into noise at the median).
// Local spacing at a point: its k-th neighbour distance d_k on a surface
// holds k points in pi d_k^2, so s = d_k sqrt(pi / k).
#pragma once

#include <Eigen/Core>
#include <span>

#include "core/geometry/kdtree.h"

namespace asbuilt::bim_scan {

// Over an evenly strided sample of at most `samples` points; 0 for fewer
// than k + 1 points. quantile in [0, 1].
double SpacingQuantile(std::span<const Eigen::Vector3f> points, const KdTree& tree, double quantile,
                       size_t samples = 20000, int k = 8);

}  // namespace asbuilt::bim_scan
