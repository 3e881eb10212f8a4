#include "core/cloud/rigid_transform.h"

#include <utility>
#include <vector>

namespace asbuilt {

void TransformCloud(PointCloud& cloud, const Eigen::Isometry3d& transform) {
  const Eigen::Matrix3d r = transform.linear();
  const Eigen::Matrix3f rf = r.cast<float>();
  // origin + local -> T(origin) + R local: the offsets stay small, so the
  // float rotation's rounding stays far below a millimetre.
  const Eigen::Vector3d origin = transform * cloud.origin();
  for (Eigen::Vector3f& p : cloud.positions()) p = (r * p.cast<double>()).cast<float>();
  for (Eigen::Vector3f& n : cloud.normals()) n = rf * n;
  // Set the new origin without recomputing the offsets (they are relative
  // to it already): move them out while the origin changes.
  std::vector<Eigen::Vector3f> local;
  std::swap(local, cloud.positions());
  cloud.SetOrigin(origin);
  std::swap(local, cloud.positions());
}

}  // namespace asbuilt
