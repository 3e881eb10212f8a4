// Step 1 of issue 4's method, computed once per dataset and cached for every
// later fit on it: near-coincident points removed, PCA normals with
// curvature and coarse region growing (core/segmentation PrepareSurfaces).
// The prepared cloud (normals, curvature, region labels) is stored as a blob
// in the store's derived-data cache under a key made of the input's SHA-256
// and the preparation parameters, so the second job on a scan skips it; the
// k-d tree and the measured scale are rebuilt from it (fast next to the
// normals).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "server/handlers/job_inputs.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

struct FittingPreparationOptions {
  int k = 30;                      // normals' and region growing's neighbours
  double smoothness_deg = 3.0;     // coarse regions: pipes stay whole, walls split from pipes
  double curvature_threshold = 0;  // 0 = from the measured noise
  size_t min_region_size = 50;
  int threads = 1;
};

struct PreparedCloud {
  PointCloud cloud;                            // deduplicated, with normals, curvature, labels = region
  std::unique_ptr<KdTree> tree;                // on cloud.positions()
  CloudScale scale;                            // measured on the prepared cloud
  std::vector<std::vector<uint32_t>> regions;  // point indices per region label
  bool from_cache = false;
  size_t duplicates_removed = 0;               // when computed now
  std::string cache_key;
};

// The derived-data key of a preparation ("fitprep:v1:<sha256>:<parameters>").
std::string FittingPreparationKey(const std::string& input_sha256, const FittingPreparationOptions& options);

Result<PreparedCloud> PrepareForFitting(jobs::JobContext& context, const ResolvedInput& input,
                                        const FittingPreparationOptions& options, const Progress& progress);

}  // namespace asbuilt::handlers
