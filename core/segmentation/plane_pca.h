// The PCA plane of a neighbourhood for the preparation's normals: the
// estimator and arithmetic of core/geometry's ComputeLocalPca (double sums
// around the query point, closed-form 3x3 eigen solver on the unit-trace
// covariance), with the same results bit for bit, written so that the
// compiler keeps the nine sums in registers. GCC 12 -O3 packs the x and y
// sums of ComputeLocalPca into one vector through the stack, a
// store-forwarding stall a neighbour that made it cost as much as the
// neighbour search (measured: 0.36 s -> 0.17 s for 730k points, k = 50).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "core/geometry/local_pca.h"

namespace asbuilt {

// PCA of points[indices] around `center`; see ComputeLocalPca.
LocalPca ComputePlanePca(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                         const Eigen::Vector3f& center);

}  // namespace asbuilt
