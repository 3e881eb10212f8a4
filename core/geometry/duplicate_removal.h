// Near-coincident point filter: keeps a point only when no point kept before
// it (in cloud order) lies within `tolerance`. Overlapping scan stations and
// double exports produce such points; they bias density-based steps
// (DBSCAN, region growing) and waste time. A parallel k-d tree pass finds
// the few points that have any neighbour that close; the order-dependent
// rule then runs over those alone.
#pragma once

#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt {

struct DuplicateOptions {
  // m; 0 = derive from the data: 1 mm, or a tenth of the median spacing when
  // that is smaller (never merges distinct samples of a dense scan).
  double tolerance = 0.0;
};

struct DuplicateResult {
  std::vector<uint32_t> kept;  // ascending
  size_t removed = 0;
  double tolerance = 0.0;      // the tolerance used
};

Result<DuplicateResult> FindNearDuplicates(const PointCloud& cloud,
                                           const DuplicateOptions& options = {},
                                           const Progress& progress = {});
Result<PointCloud> RemoveNearDuplicates(const PointCloud& cloud,
                                        const DuplicateOptions& options = {},
                                        const Progress& progress = {});

}  // namespace asbuilt
