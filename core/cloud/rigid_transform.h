// Moving a cloud by a rigid transform of global coordinates (a registration
// result) without losing its millimetres: the double origin goes through
// the transform, the float offsets and normals only through its rotation,
// so a georeferenced cloud moved between two georeferenced frames keeps
// the precision of both.
#pragma once

#include <Eigen/Geometry>

#include "core/cloud/point_cloud.h"

namespace asbuilt {

// In place: every global position p becomes transform * p, normals rotate.
void TransformCloud(PointCloud& cloud, const Eigen::Isometry3d& transform);

}  // namespace asbuilt
