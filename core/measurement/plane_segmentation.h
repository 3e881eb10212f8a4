// Multi-plane segmentation of a component cloud (issue 5, step 2; the
// paper's section 2.3.2): region growing on PCA normals from the flattest
// points (k = 50, 1.8 degrees), a RANSAC + least-squares plane per region,
// regions that are one plane split by holes (rebar, occlusion) merged back
// (coplanar within an angle and offset, and touching within a gap), and the
// remaining small regions counted as clutter. Each plane also gets its
// support: its points plus those near its border that region growing left
// out (their normals straddle the edge) but that lie on the plane, which is
// what the measurement tree's adjacency test and edge bounds use.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/cloud_statistics.h"
#include "core/segmentation/plane_fit.h"
#include "core/segmentation/region_growing.h"

namespace asbuilt {

struct PlaneSegmentationOptions {
  RegionGrowingOptions regions;   // k 50, smoothness 1.8 degrees, curvature from the noise
  double distance_threshold = 0;  // m; RANSAC/refit inlier distance; 0 = 3 x the measured noise (>= 1 mm)
  size_t min_plane_points = 500;  // smaller merged regions are clutter
  double coplanar_angle_deg = 2.0;
  double coplanar_distance = 0.02;  // m
  double merge_gap = 0.0;           // m; coplanar regions closer than this merge; 0 = 10 spacings, >= 0.1 m
  double support_radius = 0.0;      // m; border points this close to a plane's points join its support; 0 = 6 spacings
  int threads = 0;
};

struct SegmentedPlane {
  std::vector<uint32_t> points;   // RANSAC inliers of the plane's regions, ascending
  std::vector<uint32_t> support;  // points plus on-plane border points, ascending
  PlaneFit plane;
  size_t regions = 0;  // grown regions merged into this plane
};

struct PlaneSegmentation {
  std::vector<SegmentedPlane> planes;  // largest first (ties: lowest first point)
  std::vector<int32_t> labels;         // per point: plane index (fit points only), -1 = none
  CloudScale scale;
  double curvature_threshold = 0.0;
  double distance_threshold = 0.0;
  size_t grown_regions = 0;    // by region growing (of at least regions.min_region_size points)
  size_t merged_regions = 0;   // regions merged into another one of the same plane
  size_t clutter_regions = 0;  // merged regions below min_plane_points
  size_t clutter_points = 0;   // points in no plane
};

Status ValidatePlaneSegmentationOptions(const PlaneSegmentationOptions& options);

// Fills cloud.normals()/curvature(). kInvalidArgument for a bad option,
// kInvalidData for an empty cloud or non-finite points, kDegenerate for
// fewer than 20 points (no noise estimate), kCancelled.
Result<PlaneSegmentation> SegmentPlanes(PointCloud& cloud, const PlaneSegmentationOptions& options = {},
                                        const Progress& progress = {});

}  // namespace asbuilt
