// Dual-seed extraction of one component from a site cloud (issue 5, step 1;
// the paper's section 2.3.1): the ground plane is fitted by RANSAC to the
// points within seed_radius of the ground seed, points within +-band of it
// are removed everywhere, and the component is the DBSCAN cluster
// (density-connected set) that holds the component seed. The clusters do
// not depend on the component seed, so any click on the component gives the
// same points.
//
// Defaults for sparse clouds: the spacing is measured from the ground disc
// around the ground seed (points / area), eps is raised to 3 spacings when
// that is more than the default 0.1 m, and the default minimum cluster size
// 10 000 (the paper's, for a dense photogrammetric cloud of about 1 cm
// spacing) is scaled by (1 cm / spacing)^2, at least 50.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/segmentation/dbscan.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt {

struct GroundRemovalOptions {
  double seed_radius = 1.0;       // m; (0, 100]
  double band = 0.05;             // m; points within +-band of the plane are removed; (0, 10]
  double ransac_threshold = 0.02; // m; (0, 1]
};

struct DualSeedOptions {
  GroundRemovalOptions ground;
  // eps / min_cluster_size 0 = the scaled defaults above; min_points 0 = 10.
  DbscanOptions component{0.0, 0, 0, 0};
  int threads = 0;
};

struct DualSeedResult {
  PlaneFit ground;                  // local frame of the cloud; normal up (towards the component)
  std::vector<uint32_t> component;  // indices into the cloud, ascending
  uint64_t ground_points = 0;       // removed: within +-band of the ground plane
  double spacing = 0.0;             // measured on the ground disc (m)
  DbscanOptions dbscan;             // the parameters used
  uint64_t clusters = 0;            // clusters of at least min_cluster_size points
};

Status ValidateDualSeedOptions(const DualSeedOptions& options);

// Seeds are global coordinates (the cloud's own frame). Errors, each naming
// the seed and the reason: kInvalidArgument for bad options, a ground seed
// whose plane is steeper than 60 degrees or has points well below it nearby
// (the seed is on a component, not the ground), a component seed on or
// below the ground plane or with no point near it, or one on noise (in no
// cluster of min_cluster_size points); kInvalidData for too few points
// around the ground seed or non-finite input; kCancelled.
Result<DualSeedResult> ExtractComponent(const PointCloud& cloud, const Eigen::Vector3d& ground_seed,
                                        const Eigen::Vector3d& component_seed, const DualSeedOptions& options,
                                        const Progress& progress = {});

}  // namespace asbuilt
