// FPFH features (Rusu et al. 2009) of a down-sampled cloud, for the global
// registration step. PCL's FPFHEstimationOMP computes them; this header keeps
// PCL out of everyone else's compile.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::registration {

using FpfhFeature = std::array<float, 33>;

// A cloud reduced to the points that have a normal and a feature: positions
// are local (the source cloud's frame, in double), with the FPFH of each.
struct FeatureCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3f> normals;
  std::vector<FpfhFeature> features;
};

struct FeatureOptions {
  double voxel_size = 0.05;      // m; the cloud is voxelised to this first
  double normal_radius = 0.10;   // m; PCA plane normals over this radius
  double feature_radius = 0.25;  // m; FPFH radius
  int threads = 0;               // 0 = all cores
};

// Voxelises `cloud` (finite positions required), estimates normals facing the
// cloud's centroid (the same rule on scan and design, so that features agree
// whatever the scan's pose) and computes FPFH. kInvalidArgument for bad
// radii, kDegenerate when fewer than 10 points keep a feature, kCancelled.
Result<FeatureCloud> BuildFeatureCloud(const PointCloud& cloud, const FeatureOptions& options,
                                       const Progress& progress = {});

}  // namespace asbuilt::registration
