// Least-squares quadric height field over a neighbourhood, in the frame of
// its PCA plane: h(u, v) = a u^2 + b uv + c v^2 + d u + e v + f. Unlike a
// plane, it follows curved surfaces (pipes, elbows) to second order, so its
// residual measures sensor noise rather than curvature.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "core/geometry/local_pca.h"

namespace asbuilt {

struct LocalQuadric {
  Eigen::Matrix<double, 6, 1> coefficients = Eigen::Matrix<double, 6, 1>::Zero();  // a b c d e f
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // columns: u, v, normal
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     // frame origin (local coordinates)
  double rms = 0.0;   // residual RMS, corrected for the 6 fitted parameters
  bool valid = false; // false for < 10 points or a rank-deficient fit
};

// `pca` must be the PCA of the same neighbourhood (it gives the frame).
LocalQuadric FitLocalQuadric(std::span<const Eigen::Vector3f> points,
                             std::span<const uint32_t> indices, const Eigen::Vector3f& center,
                             const LocalPca& pca);

}  // namespace asbuilt
