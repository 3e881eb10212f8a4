// Region growing on normals, the algorithm of PCL's pcl::RegionGrowing, so
// that results compare one to one with PCL on the same input:
//
//  * seeds are taken in ascending curvature (ties by index);
//  * a region starts at the first unlabelled seed and grows breadth first:
//    an unlabelled neighbour (of the k nearest) joins when the angle between
//    its normal and the current point's is below the smoothness threshold
//    (|n_a . n_b| >= cos(theta), the sign of a normal does not matter);
//  * a point that joined grows the region further only when its curvature
//    is at most the curvature threshold (points on edges join, never spread);
//  * regions smaller than min_region_size or larger than max_region_size
//    are dropped (their points get no label).
//
// Differences from PCL, on purpose: points with a non-finite normal or
// curvature never join a region (in PCL a NaN normal passes every angle test
// and floods its neighbourhood); the neighbour lists are found in parallel;
// equal curvatures are ordered by index. Given the same neighbour lists the
// regions are the same as PCL's: which points a region reaches does not
// depend on the order its breadth-first search visits them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/neighbor_lists.h"

namespace asbuilt {

struct RegionGrowingOptions {
  int k = 50;                     // neighbours (the point itself included, as in PCL); range 3..1000
  double smoothness_deg = 1.8;    // max angle between neighbour normals; range (0, 90)
  // Max surface variation l0/(l0+l1+l2) of a point that spreads its region.
  // 0 = from the measured noise (CurvatureThresholdFromNoise); range [0, 1]
  // (>= 1/3 lets every point spread).
  double curvature_threshold = 0.0;
  size_t min_region_size = 50;    // points; >= 1
  size_t max_region_size = std::numeric_limits<size_t>::max();  // >= min_region_size
  int threads = 0;                // neighbour search; 0 = all cores. Results do not depend on it
};

struct RegionGrowingResult {
  std::vector<int32_t> labels;                 // per point: index into regions, -1 = in none
  std::vector<std::vector<uint32_t>> regions;  // point indices, ascending; largest region first
  double curvature_threshold = 0.0;            // the threshold used (measured when 0 was asked)
  size_t invalid_points = 0;                   // non-finite normal or curvature: in no region
  size_t dropped_regions = 0;                  // grown, but smaller/larger than allowed
  size_t unlabelled_points = 0;                // points with label -1 (invalid ones included)
};

// Checks the options (names the bad field). curvature_threshold 0 is valid here.
Status ValidateRegionGrowingOptions(const RegionGrowingOptions& options);

// Region growing over a cloud with normals and curvature (EstimateNormals or
// PrepareSurfaces). `tree` must be built on cloud.positions(). Errors:
// kInvalidArgument for a bad option, a cloud without normals or curvature,
// or a tree of another cloud; kInvalidData for an empty cloud or non-finite
// positions; kDegenerate (threshold 0) for fewer than 20 points, too few to
// measure the noise; kCancelled.
Result<RegionGrowingResult> GrowRegions(const PointCloud& cloud, const KdTree& tree,
                                        const RegionGrowingOptions& options = {},
                                        const Progress& progress = {});
// Builds its own k-d tree.
Result<RegionGrowingResult> GrowRegions(const PointCloud& cloud, const RegionGrowingOptions& options = {},
                                        const Progress& progress = {});

// The growth itself, on neighbour lists already found (options.k is taken
// from the lists; threads are unused). options.curvature_threshold is used
// as given, 0 included. normals, curvature and the lists must be equally long.
Result<RegionGrowingResult> GrowRegionsFromNeighbors(std::span<const Eigen::Vector3f> normals,
                                                     std::span<const float> curvature,
                                                     const NeighborLists& neighbors,
                                                     const RegionGrowingOptions& options,
                                                     const Progress& progress = {});
// The same with the seeds given (e.g. SeedOrder of the points in another
// order, see PrepareSurfaces): each usable point once, as SeedOrder gives them.
Result<RegionGrowingResult> GrowRegionsFromSeeds(std::span<const Eigen::Vector3f> normals,
                                                 std::span<const float> curvature, const NeighborLists& neighbors,
                                                 std::span<const uint32_t> seed_order,
                                                 const RegionGrowingOptions& options, const Progress& progress = {});

}  // namespace asbuilt
