// Statistical outlier removal (as PCL's StatisticalOutlierRemoval): a point
// is an outlier when its mean distance to its k nearest neighbours exceeds
// mean + std_ratio * stddev of that quantity over the whole cloud.
#pragma once

#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct OutlierOptions {
  int k = 20;              // neighbours, excluding the point itself (paper: k = 20)
  double std_ratio = 2.0;  // paper: 2 sigma
  int threads = 0;
};

struct OutlierResult {
  std::vector<uint32_t> inliers;   // indices kept, ascending
  size_t outliers = 0;
  double mean_distance = 0.0;      // statistics of the per-point mean distance
  double stddev_distance = 0.0;
  double threshold = 0.0;
};

Result<OutlierResult> FindStatisticalOutliers(const PointCloud& cloud, const KdTree& tree,
                                              const OutlierOptions& options = {},
                                              const Progress& progress = {});
// Convenience: builds the tree and returns the inlier cloud.
Result<PointCloud> RemoveStatisticalOutliers(const PointCloud& cloud,
                                             const OutlierOptions& options = {},
                                             const Progress& progress = {});

}  // namespace asbuilt
