#include "core/reconstruction/similarity_transform.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace asbuilt::reconstruction {

Result<Similarity3> EstimateSimilarity(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to) {
  if (from.size() != to.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("similarity: {} source points but {} targets", from.size(), to.size()));
  }
  if (from.size() < 3) {
    return MakeError(ErrorCode::kDegenerate, fmt::format("similarity: {} point pairs; 3 are needed", from.size()));
  }
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    if (!from[i].allFinite() || !to[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, fmt::format("similarity: point pair {} is not finite", i));
    }
    a.col(static_cast<Eigen::Index>(i)) = from[i];
    b.col(static_cast<Eigen::Index>(i)) = to[i];
  }
  // Collinear (or coincident) sources leave a rotation about their line
  // free: the second singular value of the centred points is ~0.
  const Eigen::Matrix3Xd centred = a.colwise() - a.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (!(sv[1] > 1e-9 * std::max(1.0, sv[0]))) {
    return MakeError(ErrorCode::kDegenerate, "similarity: the points are collinear");
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, true);
  Similarity3 s;
  s.scale = m.block<3, 3>(0, 0).col(0).norm();
  s.rotation = m.block<3, 3>(0, 0) / s.scale;
  s.translation = m.block<3, 1>(0, 3);
  return s;
}

void TransformModel(const Similarity3& transform, ColmapModel& model) {
  // The camera keeps its rays: a world direction d becomes R d, so the
  // new world-to-camera rotation is R_i R^T; its centre moves with the
  // points (the camera frame's scale is free, projections are unchanged).
  const Eigen::Quaterniond r(transform.rotation);
  for (auto& [id, image] : model.images) {
    const Eigen::Vector3d centre = transform.Apply(image.Center());
    image.rotation = (image.rotation * r.conjugate()).normalized();
    image.translation = -(image.rotation * centre);
  }
  for (auto& [id, point] : model.points) point.xyz = transform.Apply(point.xyz);
}

}  // namespace asbuilt::reconstruction
