// Global registration by RANSAC with prerejection (Buch et al. 2013), PCL's
// SampleConsensusPrerejective on FPFH correspondences: each hypothesis from
// three feature matches is rejected early when its edge lengths disagree
// (polygonal similarity) before the costly inlier count. PCL stays in the .cpp.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/registration/fpfh_features.h"

namespace asbuilt::registration {

struct RansacOptions {
  int iterations = 100000;
  double max_correspondence_distance = 0.075;  // m: inlier distance of a hypothesis
  double similarity = 0.9;                     // edge-length ratio for prerejection, [0, 1)
  int correspondence_randomness = 5;           // a sample's match is one of this many nearest features
  double inlier_fraction = 0.25;               // a hypothesis needs this share of source inliers
  uint64_t seed = 1;                           // PCL draws with rand(): seeded with srand
};

struct RansacResult {
  Eigen::Isometry3d source_to_target = Eigen::Isometry3d::Identity();
  size_t inliers = 0;
};

// kDegenerate when no hypothesis reaches the inlier fraction; kCancelled
// (checked before and after: PCL's loop itself cannot be interrupted).
Result<RansacResult> RansacPrerejective(const FeatureCloud& source, const FeatureCloud& target,
                                        const RansacOptions& options, const Progress& progress = {});

}  // namespace asbuilt::registration
