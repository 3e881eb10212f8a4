// A 3-D similarity (scale, rotation, translation): y = s R x + t. What maps
// a reconstruction's arbitrary frame onto the GPS ENU frame; its scale is
// the paper's "global scaling factor" that the report states.
#pragma once

#include <Eigen/Core>
#include <span>

#include "core/common/error.h"
#include "core/reconstruction/colmap_model.h"

namespace asbuilt::reconstruction {

struct Similarity3 {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }
};

// Least squares (Umeyama 1991) from >= 3 non-collinear pairs.
// kInvalidArgument for different sizes or non-finite points, kDegenerate
// for fewer than 3 pairs or (nearly) collinear ones.
Result<Similarity3> EstimateSimilarity(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to);

// Moves the whole model (poses and points) by the similarity.
void TransformModel(const Similarity3& transform, ColmapModel& model);

}  // namespace asbuilt::reconstruction
