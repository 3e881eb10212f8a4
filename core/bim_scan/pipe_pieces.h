// Straight round pipes of one instance: the automatic cylinder detection of
// core/fitting (efficient RANSAC, Ceres refinement, checks that reject
// elbows and reducers, coaxial merging, trimming at gaps), each trimmed
// piece a StraightPiece.
#pragma once

#include <span>
#include <vector>

#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt::bim_scan {

struct PipeSearch {
  double min_radius_m = 0.01;
  double max_radius_m = 0.4;
  int threads = 0;
};

// `region`: instance points still unclaimed (empty: none are searched).
// Errors as DetectCylinders (kCancelled included).
Result<std::vector<StraightPiece>> DetectPipePieces(const PointCloud& instance, const KdTree& tree,
                                                    const CloudScale& scale, std::span<const uint32_t> region,
                                                    const PipeSearch& search, const Progress& progress = {});

}  // namespace asbuilt::bim_scan
