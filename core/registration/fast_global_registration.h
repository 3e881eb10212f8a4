// The optimisation of Fast Global Registration (Zhou, Park, Koltun, ECCV
// 2016): a rigid transform minimising the Geman-McClure penalty
// rho(r) = mu r^2 / (mu + r^2) over fixed feature correspondences, by
// line processes (iteratively reweighted Gauss-Newton, weight
// (mu / (mu + r^2))^2) with graduated non-convexity: mu starts at the
// squared extent of the data, where the penalty is nearly quadratic, and
// shrinks until it reaches the squared correspondence distance delta^2.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/registration/feature_matching.h"

namespace asbuilt::registration {

struct FgrOptions {
  int iterations = 64;                       // Gauss-Newton steps, [1, 10'000'000]
  double max_correspondence_distance = 0.075;  // delta (m): the last mu is delta^2
  // mu /= factor every 4 iterations; the factor grows past this when needed
  // so that mu reaches delta^2 with 8 iterations to spare (the paper's
  // halving and Open3D's 1.4 both stop short on a floor-sized scan).
  double division_factor = 1.4;
};

struct FgrResult {
  Eigen::Isometry3d source_to_target = Eigen::Isometry3d::Identity();
  int iterations = 0;
  size_t inliers = 0;  // correspondences within delta at the end
  // The pose at the end of each mu level, widest first (the last is
  // source_to_target): with few true matches among many repeated structure
  // features, a wider level can sit in the right basin where the narrowest
  // has locked onto a wrong one; the caller may test them.
  std::vector<Eigen::Isometry3d> level_poses;
};

// source_points / target_points: the whole clouds (their means and extent
// set the frame and the first mu); correspondences index into them.
// kDegenerate for fewer than 3 correspondences, kCancelled.
Result<FgrResult> OptimizeFgr(std::span<const Eigen::Vector3d> source_points,
                              std::span<const Eigen::Vector3d> target_points,
                              std::span<const Correspondence> correspondences, const FgrOptions& options,
                              const Progress& progress = {});

}  // namespace asbuilt::registration
