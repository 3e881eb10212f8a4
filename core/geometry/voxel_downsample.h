// Voxel-grid down-sampling: one point per occupied cubic voxel, at the
// centroid of the voxel's points (as PCL's VoxelGrid). Normals and colours
// are averaged, intensity averaged, labels and object ids take the value of
// the voxel's majority, and extra fields / original_index come from the point
// nearest the centroid (a real measured value, not a blend).
#pragma once

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt {

struct VoxelOptions {
  double voxel_size = 0.0;  // m; must be > 0
};

// Voxels are aligned to the cloud's origin (not to its bounds), so two
// clouds in the same frame are gridded identically.
Result<PointCloud> VoxelDownsample(const PointCloud& cloud, const VoxelOptions& options,
                                   const Progress& progress = {});

}  // namespace asbuilt
