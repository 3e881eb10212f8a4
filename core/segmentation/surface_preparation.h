// Preparation of a dataset for picking and fitting (issue 4, method step 1):
// PCA normals with curvature and region growing, sharing one k-nearest
// search per point (the normals' neighbourhood is the region growing's; all
// points' lists found at once by neighbor_lists.h), in parallel. The estimator is PCL's NormalEstimation one (plane of the k
// nearest, curvature = surface variation), so the regions compare with PCL's
// NormalEstimationOMP + RegionGrowing on the same parameters.
#pragma once

#include <optional>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/region_growing.h"

namespace asbuilt {

struct SurfacePreparationOptions {
  RegionGrowingOptions regions;  // regions.k is also the normals' k
  // Global position the normals face (a scanner station); without one they
  // face +z (then +x, +y), like EstimateNormals. Region growing ignores the sign.
  std::optional<Eigen::Vector3d> viewpoint;
};

struct SurfacePreparation {
  RegionGrowingResult regions;
  CloudScale scale;            // measured spacing and noise (curvature threshold, later fits)
  size_t invalid_normals = 0;  // degenerate neighbourhoods (coincident, collinear): NaN normal
};

// Fills cloud.normals() and cloud.curvature() (replacing any) and grows the
// regions; labels and region indices refer to the cloud's own order. This
// overload works on a Z-order (Morton) copy of the positions with its own
// k-d tree, so that a point's neighbours lie close in memory (measured on
// 5M scan-order points under load: 31 s -> 21 s); the result is the same as
// in the cloud's order (seeds keep their order by curvature, then original
// index). Errors: kInvalidArgument for a bad option, kInvalidData for an
// empty cloud or non-finite positions, kDegenerate for fewer than 20 points
// (the noise cannot be measured), kCancelled.
Result<SurfacePreparation> PrepareSurfaces(PointCloud& cloud, const SurfacePreparationOptions& options = {},
                                           const Progress& progress = {});
// The same in the cloud's own order with the caller's `tree` (built on
// cloud.positions(); kInvalidArgument otherwise): for clouds already stored
// Morton-sorted, which gain nothing from a copy.
Result<SurfacePreparation> PrepareSurfaces(PointCloud& cloud, const KdTree& tree,
                                           const SurfacePreparationOptions& options = {},
                                           const Progress& progress = {});

}  // namespace asbuilt
