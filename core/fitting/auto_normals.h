// Normals for the automatic cylinder detection. The preparation's normals
// (PCA of the 50 nearest, PrepareSurfaces) are good on walls and large
// pipes but not on a small pipe far from the scanner, where 50 neighbours
// reach round a good part of it: on a scanned rack an NPS 1 1/2 pipe's
// normals were a median 37 deg off radial, and no candidate drawn from
// them survived a 20 deg normal threshold. So where the cloud has no
// normals, or (with max_kept_curvature >= 0) the point's curvature
// (surface variation) says its neighbourhood is not flat, the normal is
// re-estimated as the tangent
// plane at the point of a least-squares quadric over its k nearest points
// (core/geometry/local_quadric.h), which follows a curved surface.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct DetectionNormalsOptions {
  int k = 16;                    // neighbours of a re-estimated normal
  // The cloud's normal is kept up to this curvature; < 0: always kept.
  // Re-estimating the curved points' normals of a scanned rack (15 % of the
  // points) was measured to lose more than it gains: the detection took 3x
  // longer (edges and clutter draw many more candidates) and found one pipe
  // fewer, so the detection keeps the preparation's normals where it has them.
  float max_kept_curvature = -1.0f;
  int threads = 0;
};

// Per cloud index (NaN where no normal could be estimated and for points
// not in `points`). `cancelled` is set when progress asked to stop.
std::vector<Eigen::Vector3f> DetectionNormals(const PointCloud& cloud, const KdTree& tree,
                                              std::span<const uint32_t> points,
                                              const DetectionNormalsOptions& options, const Progress& progress,
                                              bool& cancelled, size_t* reestimated = nullptr);

}  // namespace asbuilt
