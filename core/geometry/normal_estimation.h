// PCA normals with curvature (surface variation), parallel over points.
#pragma once

#include <optional>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/neighborhood.h"

namespace asbuilt {

enum class NormalModel {
  kPlane,    // PCA plane normal (as PCL's NormalEstimation and Open3D)
  kQuadric,  // tangent plane of a local quadric through the point (needs >= 10
             // neighbours, else the plane): follows curved surfaces; on pipes
             // seen from one side it cut the median error from 7.4 to 2.0 deg
};

struct NormalOptions {
  NeighborhoodOptions neighborhood;
  NormalModel model = NormalModel::kQuadric;
  // Global position the normals should face (a scanner station). Without
  // one, normals are oriented to +z (then +x, +y for vertical ones), which
  // is deterministic but not consistent around a closed surface.
  std::optional<Eigen::Vector3d> viewpoint;
  int threads = 0;  // 0 = all cores
};

struct NormalReport {
  double radius = 0.0;       // radius used (0 for kKnn)
  int k = 0;                 // k used (kKnn), else the neighbour cap
  CloudScale scale;          // measured, for kAuto
  size_t invalid = 0;        // points with too few neighbours: normal and curvature NaN
  size_t sparse_fallback = 0;  // kAuto: points whose radius held too few, given k nearest
  double mean_neighbors = 0.0;
};

// Fills cloud.normals() and cloud.curvature(). `tree` must be built on
// cloud.positions().
Result<NormalReport> EstimateNormals(PointCloud& cloud, const KdTree& tree,
                                     const NormalOptions& options = {},
                                     const Progress& progress = {});
// Builds its own k-d tree.
Result<NormalReport> EstimateNormals(PointCloud& cloud, const NormalOptions& options = {},
                                     const Progress& progress = {});

}  // namespace asbuilt
