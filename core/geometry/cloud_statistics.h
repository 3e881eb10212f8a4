// Scale statistics measured from the data, from which the other algorithms
// derive their defaults (neighbourhood radius, voxel size, duplicate
// tolerance) instead of assuming the density of one scanner.
#pragma once

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct CloudScale {
  double spacing = 0.0;  // 1/sqrt(areal density), median over samples (m); a grid's pitch
  double noise = 0.0;    // robust std. deviation of points off their local surface (m)
  size_t samples = 0;    // points the estimate is based on
};

struct CloudScaleOptions {
  size_t max_samples = 20000;  // evenly strided sample of the cloud
  int threads = 0;
};

// Needs >= 20 finite points. The noise estimate fits a local quadric height
// field at a radius of 4 x spacing (about 50 neighbours on a surface) and
// takes the median RMS residual (corrected for the 6 fitted parameters), so
// edges and curved parts do not dominate it.
Result<CloudScale> EstimateCloudScale(const PointCloud& cloud, const KdTree& tree,
                                      const CloudScaleOptions& options = {},
                                      const Progress& progress = {});

}  // namespace asbuilt
