// Principal component analysis of a point neighbourhood: the plane normal
// (eigenvector of the smallest eigenvalue of the covariance) and the surface
// variation lambda0 / (lambda0 + lambda1 + lambda2) that PCL calls curvature.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace asbuilt {

struct LocalPca {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit, sign arbitrary
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // ascending, of the covariance
  float curvature = 0.0f;  // lambda0 / sum; 0 on a plane, 1/3 for isotropic scatter
  bool valid = false;      // false for < 3 points, coincident or collinear points
};

// PCA of points[indices]. Accumulates in double around `center` (usually
// the query point) so distant georeferenced offsets do not cost precision.
LocalPca ComputeLocalPca(std::span<const Eigen::Vector3f> points,
                         std::span<const uint32_t> indices, const Eigen::Vector3f& center);

}  // namespace asbuilt
