// PCL's cylinder fit, the reference of the pick accuracy benchmark, behind a
// plain interface so that PCL headers stay in reference_pcl_cylinder.cpp.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace asbuilt::bench {

// The settings of PCL's cylinder_segmentation tutorial, which is how a PCL
// user writes it: normals from the k nearest, SACMODEL_CYLINDER with
// SAC_RANSAC, normal distance weight 0.1, 10000 iterations, coefficients
// optimised. The distance threshold and radius limits come from the caller
// (from the data: the measured noise, the catalog's radii).
struct PclCylinderOptions {
  int normal_k = 50;
  double normal_distance_weight = 0.1;
  int max_iterations = 10000;
  double distance_threshold_m = 0.006;
  double min_radius_m = 0.005;
  double max_radius_m = 0.4;
};

struct PclCylinderFit {
  bool found = false;  // false when RANSAC found no model
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
  double radius = 0.0;
  size_t inliers = 0;
  double normals_seconds = 0.0;  // NormalEstimation with its own kd-tree
  double fit_seconds = 0.0;      // SACSegmentationFromNormals::segment
};

// One cylinder in `points` (local float coordinates). Data conversion is
// not timed.
PclCylinderFit PclFitCylinder(const std::vector<Eigen::Vector3f>& points, const PclCylinderOptions& options);

}  // namespace asbuilt::bench
