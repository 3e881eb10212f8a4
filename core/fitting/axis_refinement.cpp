#include "core/fitting/axis_refinement.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/fitting/cylinder.h"
#include "core/geometry/local_pca.h"
#include "core/geometry/local_quadric.h"

namespace asbuilt {
namespace {

// Normal of the local quadric's tangent plane at point i (NaN if none).
Eigen::Vector3d QuadricNormal(const KdTree& tree, uint32_t i, double radius) {
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  const auto points = tree.points();
  tree.RadiusKnn(points[i], static_cast<float>(radius), 200, idx, d2);
  const LocalPca pca = ComputeLocalPca(points, idx, points[i]);
  if (!pca.valid) return Eigen::Vector3d::Constant(std::nan(""));
  const LocalQuadric q = FitLocalQuadric(points, idx, points[i], pca);
  if (!q.valid) return pca.normal.cast<double>().normalized();
  return (q.frame.col(2) - q.coefficients[3] * q.frame.col(0) - q.coefficients[4] * q.frame.col(1)).normalized();
}

Status Validate(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, const AxisRefinementOptions& o,
                bool need_normals) {
  if (!origin.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "origin: not a finite point");
  if (!axis.allFinite() || !(axis.norm() > 0)) return MakeError(ErrorCode::kInvalidArgument, "initial_axis: not a finite non-zero vector");
  if (!(o.band_width > 0) || !std::isfinite(o.band_width)) return MakeError(ErrorCode::kInvalidArgument, "band_width: must be > 0");
  if (!(o.radius_bound > 0) || !std::isfinite(o.radius_bound)) return MakeError(ErrorCode::kInvalidArgument, "radius_bound: must be > 0");
  if (o.max_iterations < 1 || o.max_iterations > 1000) return MakeError(ErrorCode::kInvalidArgument, "max_iterations: must be in [1, 1000]");
  if (!(o.convergence_deg > 0) || o.convergence_deg > 10) return MakeError(ErrorCode::kInvalidArgument, "convergence_deg: must be in (0, 10]");
  if (need_normals && !(o.normal_radius > 0)) return MakeError(ErrorCode::kInvalidArgument, "normal_radius: must be > 0 for a cloud without normals");
  return Status::Ok();
}

}  // namespace

Result<AxisRefinement> RefineAxis(const KdTree& tree, std::span<const Eigen::Vector3f> normals,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& initial_axis,
                                  const AxisRefinementOptions& options, const Progress& progress) {
  const bool own_normals = normals.empty();
  if (Status s = Validate(origin, initial_axis, options, own_normals); !s.ok()) return s.error();
  if (!own_normals && normals.size() != tree.size())
    return MakeError(ErrorCode::kInvalidArgument, "normals: must be empty or one per point of the tree");
  const auto points = tree.points();
  std::unordered_map<uint32_t, Eigen::Vector3d> cache;  // normals estimated here, across iterations
  auto normal_of = [&](uint32_t i) -> Eigen::Vector3d {
    if (!own_normals) return normals[i].cast<double>();
    auto it = cache.find(i);
    if (it == cache.end()) it = cache.emplace(i, QuadricNormal(tree, i, options.normal_radius)).first;
    return it->second;
  };

  AxisRefinement out;
  out.axis = initial_axis.normalized();
  std::vector<uint32_t> near;
  std::vector<float> d2;
  tree.Radius(origin.cast<float>(), static_cast<float>(options.radius_bound), near, d2);
  const Cylinder known{origin, out.axis, options.annulus_radius};
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!progress.Update("axis refinement", static_cast<double>(it) / options.max_iterations))
      return MakeError(ErrorCode::kCancelled, "axis refinement cancelled");
    out.band.clear();
    std::vector<Eigen::Vector3d> gauss;
    for (const uint32_t i : near) {
      const Eigen::Vector3d p = points[i].cast<double>();
      if (std::abs((p - origin).dot(out.axis)) > 0.5 * options.band_width) continue;
      if (options.annulus_tolerance > 0 &&
          std::abs(DistanceToAxis(Cylinder{known.point, out.axis, 0}, p) - options.annulus_radius) > options.annulus_tolerance)
        continue;
      const Eigen::Vector3d n = normal_of(i);
      if (!n.allFinite()) continue;
      out.band.push_back(i);
      gauss.push_back(n);
    }
    if (gauss.size() < 6)
      return MakeError(ErrorCode::kDegenerate, "axis refinement: " + std::to_string(gauss.size()) +
                                                   " band points with normals (need 6)");
    // Iteratively reweighted Gauss map: Cauchy weights on n . axis.
    Eigen::Vector3d axis = out.axis;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    for (int pass = 0; pass < 3; ++pass) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (const auto& n : gauss) {
        const double r = n.dot(axis) / options.normal_scale;
        m += (1.0 / (1.0 + r * r)) * n * n.transpose();
      }
      solver.compute(m);
      Eigen::Vector3d next = solver.eigenvectors().col(0);
      if (next.dot(axis) < 0) next = -next;
      axis = next;
    }
    const Eigen::Vector3d ev = solver.eigenvalues();
    out.eigen_ratio = ev[1] > 0 ? ev[0] / ev[1] : 1.0;
    out.last_turn_deg = AxisAngleDeg(axis, out.axis);
    out.axis = axis;
    out.iterations = it + 1;
    if (out.last_turn_deg < options.convergence_deg) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace asbuilt
