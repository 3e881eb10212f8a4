#include "core/registration/fast_global_registration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace asbuilt::registration {

namespace {

Eigen::Vector3d Mean(std::span<const Eigen::Vector3d> points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

double MaxDistance(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& centre) {
  double best = 0.0;
  for (const Eigen::Vector3d& p : points) best = std::max(best, (p - centre).norm());
  return best;
}

// A small rigid motion from a 6-vector (rotation vector, translation).
Eigen::Isometry3d ExpSe3(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d omega = xi.head<3>();
  const double angle = omega.norm();
  if (angle > 0.0) delta.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
  delta.translation() = xi.tail<3>();
  return delta;
}

}  // namespace

Result<FgrResult> OptimizeFgr(std::span<const Eigen::Vector3d> source_points,
                              std::span<const Eigen::Vector3d> target_points,
                              std::span<const Correspondence> correspondences, const FgrOptions& options,
                              const Progress& progress) {
  if (correspondences.size() < 3) {
    return MakeError(ErrorCode::kDegenerate,
                     fmt::format("fast global registration needs at least 3 feature correspondences, got {}",
                                 correspondences.size()));
  }
  const Eigen::Vector3d source_mean = Mean(source_points);
  const Eigen::Vector3d target_mean = Mean(target_points);
  const double extent = std::max(MaxDistance(source_points, source_mean), MaxDistance(target_points, target_mean));
  const double mu_min = options.max_correspondence_distance * options.max_correspondence_distance;
  double mu = std::max(0.0625 * extent * extent, mu_min);
  const int decreases = std::max(1, options.iterations / 4 - 2);
  const double factor = std::max(options.division_factor, std::pow(mu / mu_min, 1.0 / decreases));

  std::vector<Eigen::Vector3d> p(correspondences.size()), q(correspondences.size());
  for (size_t c = 0; c < correspondences.size(); ++c) {
    p[c] = source_points[correspondences[c].source] - source_mean;
    q[c] = target_points[correspondences[c].target] - target_mean;
  }
  Eigen::Isometry3d centred = Eigen::Isometry3d::Identity();
  FgrResult result;
  const auto pose_of = [&](const Eigen::Isometry3d& c) {
    return Eigen::Isometry3d(Eigen::Translation3d(target_mean) * c * Eigen::Translation3d(-source_mean));
  };
  for (int it = 0; it < options.iterations; ++it) {
    if (it > 0 && it % 4 == 0) {
      result.level_poses.push_back(pose_of(centred));
      mu = std::max(mu_min, mu / factor);
    }
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t c = 0; c < p.size(); ++c) {
      const Eigen::Vector3d moved = centred * p[c];
      const Eigen::Vector3d r = moved - q[c];
      const double l = mu / (mu + r.squaredNorm());  // the line process, closed form
      const double w = l * l;
      Eigen::Matrix<double, 3, 6> j;
      j.leftCols<3>() << 0.0, moved.z(), -moved.y(), -moved.z(), 0.0, moved.x(), moved.y(), -moved.x(), 0.0;
      j.rightCols<3>().setIdentity();
      jtj.noalias() += w * j.transpose() * j;
      jtr.noalias() += w * j.transpose() * r;
    }
    const Eigen::Matrix<double, 6, 1> xi = jtj.ldlt().solve(-jtr);
    if (!xi.allFinite()) {
      return MakeError(ErrorCode::kDegenerate, "fast global registration: the correspondences do not fix a pose");
    }
    centred = ExpSe3(xi) * centred;
    result.iterations = it + 1;
    if (!progress.Update("registration: global", static_cast<double>(it + 1) / options.iterations)) {
      return MakeError(ErrorCode::kCancelled, "registration cancelled during fast global registration");
    }
  }
  for (size_t c = 0; c < p.size(); ++c) {
    if ((centred * p[c] - q[c]).squaredNorm() < mu_min) ++result.inliers;
  }
  result.source_to_target = pose_of(centred);
  result.level_poses.push_back(result.source_to_target);
  return result;
}

}  // namespace asbuilt::registration
