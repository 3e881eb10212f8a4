#include "core/segmentation/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace asbuilt {

namespace {

uint32_t IndexAt(std::span<const uint32_t> indices, size_t i) {
  return indices.empty() ? static_cast<uint32_t>(i) : indices[i];
}

std::vector<uint32_t> InliersOf(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                                size_t count, const Eigen::Vector3d& n, double d, double threshold) {
  std::vector<uint32_t> inliers;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t p = IndexAt(indices, i);
    if (std::abs(n.dot(points[p].cast<double>()) + d) <= threshold) inliers.push_back(p);
  }
  std::sort(inliers.begin(), inliers.end());
  return inliers;
}

}  // namespace

double PlaneFit::offset_sigma() const { return points > 0 ? rms / std::sqrt(static_cast<double>(points)) : 0.0; }
double PlaneFit::tilt1_sigma() const {
  return points > 0 && spread1 > 0 ? rms / std::sqrt(static_cast<double>(points) * spread1) : 0.0;
}
double PlaneFit::tilt2_sigma() const {
  return points > 0 && spread2 > 0 ? rms / std::sqrt(static_cast<double>(points) * spread2) : 0.0;
}

PlaneFit PlaneFit::Flipped() const {
  PlaneFit f = *this;
  f.normal = -normal;
  f.d = -d;
  f.axis2 = -axis2;  // keeps (axis1, axis2, normal) right-handed
  return f;
}

Result<PlaneFit> FitPlaneLeastSquares(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices) {
  const size_t count = indices.empty() ? points.size() : indices.size();
  if (count < 3) return MakeError(ErrorCode::kDegenerate, "plane fit: fewer than 3 points");
  const Eigen::Vector3d ref = points[IndexAt(indices, 0)].cast<double>();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d q = points[IndexAt(indices, i)].cast<double>() - ref;
    sum += q;
    sum_sq += q * q.transpose();
  }
  const double n = static_cast<double>(count);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = sum_sq / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d values = eig.eigenvalues().cwiseMax(0.0);  // ascending
  if (!(values[1] > 1e-12 * std::max(1.0, values[2]))) {
    return MakeError(ErrorCode::kDegenerate, "plane fit: the " + std::to_string(count) + " points are collinear");
  }
  PlaneFit fit;
  fit.centroid = ref + mean;
  fit.normal = eig.eigenvectors().col(0).normalized();
  fit.axis1 = eig.eigenvectors().col(2).normalized();
  fit.axis2 = fit.normal.cross(fit.axis1).normalized();
  fit.d = -fit.normal.dot(fit.centroid);
  fit.spread1 = values[2];
  fit.spread2 = values[1];
  // Residual RMS corrected for the 3 fitted parameters.
  fit.rms = count > 3 ? std::sqrt(values[0] * n / (n - 3.0)) : 0.0;
  fit.points = count;
  return fit;
}

Result<PlaneRansacResult> FitPlaneRansac(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                                         const PlaneRansacOptions& o) {
  if (!(o.threshold > 0.0) || o.iterations < 1 || o.max_scored < 100 || o.refits < 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "plane RANSAC: threshold must be > 0, iterations >= 1, max_scored >= 100, refits >= 0");
  }
  const size_t count = indices.empty() ? points.size() : indices.size();
  if (count < 3) return MakeError(ErrorCode::kDegenerate, "plane RANSAC: fewer than 3 points");
  const size_t stride = std::max<size_t>(1, count / o.max_scored);
  std::mt19937_64 rng(o.seed);
  size_t best_score = 0;
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  double best_d = 0.0;
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::Vector3d a = points[IndexAt(indices, rng() % count)].cast<double>();
    const Eigen::Vector3d b = points[IndexAt(indices, rng() % count)].cast<double>();
    const Eigen::Vector3d c = points[IndexAt(indices, rng() % count)].cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (!(cross.norm() > 1e-12)) continue;
    const Eigen::Vector3d n = cross.normalized();
    const double d = -n.dot(a);
    size_t score = 0;
    for (size_t i = 0; i < count; i += stride) {
      score += std::abs(n.dot(points[IndexAt(indices, i)].cast<double>()) + d) <= o.threshold;
    }
    if (score > best_score) {
      best_score = score;
      best_n = n;
      best_d = d;
    }
  }
  if (best_score == 0) return MakeError(ErrorCode::kDegenerate, "plane RANSAC: no plane through 3 distinct points");
  PlaneRansacResult result;
  result.inliers = InliersOf(points, indices, count, best_n, best_d, o.threshold);
  for (int r = 0; r <= o.refits; ++r) {
    auto fit = FitPlaneLeastSquares(points, result.inliers);
    if (!fit.ok()) return fit.error();
    result.plane = *fit;
    if (r == o.refits) break;
    auto next = InliersOf(points, indices, count, fit->normal, fit->d, o.threshold);
    if (next.size() < 3) break;
    result.inliers = std::move(next);
  }
  return result;
}

}  // namespace asbuilt
