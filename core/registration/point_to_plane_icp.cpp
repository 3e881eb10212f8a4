#include "core/registration/point_to_plane_icp.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <thread>

namespace asbuilt::registration {

namespace {

// The normal equations of one linearised step, summed over a block of points.
struct NormalEquations {
  Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
  double squared = 0.0;
  size_t count = 0;

  void Add(const NormalEquations& o) {
    jtj += o.jtj;
    jtr += o.jtr;
    squared += o.squared;
    count += o.count;
  }
};

int ThreadCount(int requested, size_t work) {
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int wanted = requested > 0 ? requested : hw;
  return std::clamp(static_cast<int>(work / 20000), 1, wanted);
}

// Residuals n . (T p - q) of the inliers within `distance`, accumulated.
NormalEquations Accumulate(std::span<const Eigen::Vector3d> source, const IcpTarget& target,
                           const Eigen::Isometry3d& pose, double distance, int threads) {
  const int n_threads = ThreadCount(threads, source.size());
  std::vector<NormalEquations> parts(static_cast<size_t>(n_threads));
  const auto work = [&](int t) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    NormalEquations& eq = parts[static_cast<size_t>(t)];
    const size_t begin = source.size() * t / n_threads;
    const size_t end = source.size() * (t + 1) / n_threads;
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d moved = pose * source[i];
      // The nearest sample may lie up to a spacing away along the surface;
      // the surface itself must lie within `distance`.
      const int64_t j = target.Nearest(moved, distance + target.spacing(), idx, d2);
      if (j < 0) continue;
      const Eigen::Vector3d n = target.normal(static_cast<size_t>(j)).cast<double>();
      const double r = n.dot(moved - target.point(static_cast<size_t>(j)).cast<double>());
      if (std::abs(r) > distance) continue;
      Eigen::Matrix<double, 6, 1> jac;
      jac.head<3>() = moved.cross(n);
      jac.tail<3>() = n;
      eq.jtj.noalias() += jac * jac.transpose();
      eq.jtr.noalias() += jac * r;
      eq.squared += r * r;
      ++eq.count;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  NormalEquations total;
  for (const NormalEquations& p : parts) total.Add(p);
  return total;
}

AlignmentQuality Quality(const NormalEquations& eq, size_t source_size, double distance) {
  AlignmentQuality q;
  q.correspondences = eq.count;
  q.rmse = eq.count > 0 ? std::sqrt(eq.squared / static_cast<double>(eq.count)) : 0.0;
  q.fitness = source_size > 0 ? static_cast<double>(eq.count) / static_cast<double>(source_size) : 0.0;
  q.distance = distance;
  return q;
}

Eigen::Isometry3d StepFromSolution(const Eigen::Matrix<double, 6, 1>& x) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  const double angle = x.head<3>().norm();
  if (angle > 0.0) step.linear() = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
  step.translation() = x.tail<3>();
  return step;
}

// The distances of the stages: max, max/3, ... while above min, then min.
std::vector<double> StageDistances(const IcpOptions& options) {
  std::vector<double> stages;
  for (double d = options.max_correspondence_distance; d > options.min_correspondence_distance * 1.0001; d /= 3.0) {
    stages.push_back(d);
  }
  stages.push_back(options.min_correspondence_distance);
  return stages;
}

}  // namespace

std::vector<Eigen::Vector3d> EvenSubset(std::span<const Eigen::Vector3d> points, size_t count) {
  std::vector<Eigen::Vector3d> subset;
  if (count == 0 || points.size() <= count) return subset;
  subset.reserve(count);
  for (size_t k = 0; k < count; ++k) subset.push_back(points[k * points.size() / count]);
  return subset;
}

IcpTarget::IcpTarget(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals, double spacing)
    : points_(std::move(points)), normals_(std::move(normals)), spacing_(spacing), tree_(points_) {}

int64_t IcpTarget::Nearest(const Eigen::Vector3d& p, double max_distance, std::vector<uint32_t>& scratch_i,
                           std::vector<float>& scratch_d) const {
  tree_.Knn(p.cast<float>(), 1, scratch_i, scratch_d);
  if (scratch_i.empty() || static_cast<double>(scratch_d[0]) > max_distance * max_distance) return -1;
  return scratch_i[0];
}

AlignmentQuality EvaluateAlignment(std::span<const Eigen::Vector3d> source, const IcpTarget& target,
                                   const Eigen::Isometry3d& source_to_target, double distance, int threads) {
  return Quality(Accumulate(source, target, source_to_target, distance, threads), source.size(), distance);
}

Result<IcpResult> PointToPlaneIcp(std::span<const Eigen::Vector3d> source, const IcpTarget& target,
                                  const Eigen::Isometry3d& initial, const IcpOptions& options,
                                  const Progress& progress) {
  IcpResult result;
  result.source_to_target = initial;
  const std::vector<double> stages = StageDistances(options);
  for (size_t s = 0; s < stages.size(); ++s) {
    // Early stages only bring the pose near: an even subset of the points
    // does that at a fraction of the cost; the last stage uses them all.
    const std::vector<Eigen::Vector3d> subset =
        s + 1 < stages.size() ? EvenSubset(source, options.early_stage_points) : std::vector<Eigen::Vector3d>{};
    const std::span<const Eigen::Vector3d> points = subset.empty() ? source : std::span<const Eigen::Vector3d>(subset);
    double previous_rmse = -1.0;
    for (int it = 0; it < options.max_iterations; ++it) {
      const NormalEquations eq = Accumulate(points, target, result.source_to_target, stages[s], options.threads);
      // Too few partners: no pose to refine; the caller sees it in the
      // final quality (the scan does not overlap the structure).
      if (eq.count < 6) {
        result.quality = EvaluateAlignment(source, target, result.source_to_target, stages.back(), options.threads);
        return result;
      }
      // Six free directions need a well-conditioned system: a single plane
      // or parallel walls alone leave one undetermined.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(eq.jtj);
      if (eig.eigenvalues()(0) < 1e-9 * eig.eigenvalues()(5)) {
        return MakeError(ErrorCode::kDegenerate,
                         "ICP: the structure in view does not fix all six degrees of freedom (one plane, or "
                         "parallel planes only)");
      }
      const Eigen::Matrix<double, 6, 1> x = eq.jtj.ldlt().solve(-eq.jtr);
      result.source_to_target = StepFromSolution(x) * result.source_to_target;
      ++result.iterations;
      const double rmse = Quality(eq, points.size(), stages[s]).rmse;
      const double fraction = (s + static_cast<double>(it + 1) / options.max_iterations) / stages.size();
      if (!progress.Update("registration: icp", fraction)) {
        return MakeError(ErrorCode::kCancelled, "registration cancelled during ICP");
      }
      const bool converged =
          x.norm() < 1e-9 || (previous_rmse >= 0.0 && std::abs(previous_rmse - rmse) <=
                                                         options.relative_rmse * std::max(previous_rmse, 1e-12));
      previous_rmse = rmse;
      if (converged) break;
    }
    result.stages = static_cast<int>(s + 1);
  }
  result.quality = EvaluateAlignment(source, target, result.source_to_target, stages.back(), options.threads);
  return result;
}

}  // namespace asbuilt::registration
