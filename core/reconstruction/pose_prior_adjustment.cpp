#include "core/reconstruction/pose_prior_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "core/reconstruction/camera_projection.h"

namespace asbuilt::reconstruction {
namespace {

struct ReprojectionCost {
  ReprojectionCost(const Eigen::Vector2d& observed, int32_t model_id) : observed(observed), model_id(model_id) {}

  template <typename T>
  bool operator()(const T* q, const T* t, const T* point, const T* params, T* residual) const {
    T camera[3];
    ceres::QuaternionRotatePoint(q, point, camera);
    for (int k = 0; k < 3; ++k) camera[k] += t[k];
    // A point behind the camera gives a large but finite residual rather
    // than a division by ~0: the Huber loss then caps its weight.
    const T z = camera[2] > T(1e-9) ? camera[2] : T(1e-9);
    T pixel[2];
    if (!ProjectNormalized(model_id, params, camera[0] / z, camera[1] / z, pixel)) return false;
    residual[0] = pixel[0] - observed.x();
    residual[1] = pixel[1] - observed.y();
    return true;
  }

  Eigen::Vector2d observed;
  int32_t model_id;
};

template <int kParams>
ceres::CostFunction* MakeReprojectionCost(const Eigen::Vector2d& xy, int32_t model_id) {
  return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 3, 3, kParams>(new ReprojectionCost(xy, model_id));
}

ceres::CostFunction* ReprojectionCostFor(const Eigen::Vector2d& xy, int32_t model_id) {
  switch (CameraModelParamCount(model_id)) {
    case 3: return MakeReprojectionCost<3>(xy, model_id);
    case 4: return MakeReprojectionCost<4>(xy, model_id);
    case 5: return MakeReprojectionCost<5>(xy, model_id);
    default: return MakeReprojectionCost<8>(xy, model_id);
  }
}

struct CentrePriorCost {
  CentrePriorCost(const PositionPrior& prior) : prior(prior) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const T inverse[4] = {q[0], -q[1], -q[2], -q[3]};
    T centre[3];
    ceres::QuaternionRotatePoint(inverse, t, centre);
    const double sigma[3] = {prior.horizontal_sigma_m, prior.horizontal_sigma_m, prior.vertical_sigma_m};
    for (int k = 0; k < 3; ++k) residual[k] = (-centre[k] - T(prior.position[k])) / T(sigma[k]);
    return true;
  }

  PositionPrior prior;
};

struct PoseBlock {
  double q[4];  // w x y z, COLMAP's order and Ceres's
  double t[3];
};

Status CheckInputs(const ColmapModel& model, const std::map<uint32_t, PositionPrior>& priors,
                   const PosePriorOptions& options) {
  size_t usable = 0;
  for (const auto& [id, prior] : priors) {
    if (!(prior.horizontal_sigma_m > 0.0) || !(prior.vertical_sigma_m > 0.0) ||
        !std::isfinite(prior.horizontal_sigma_m) || !std::isfinite(prior.vertical_sigma_m) ||
        !prior.position.allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, fmt::format("position prior of image {}: sigma must be finite "
                                                                "and positive, position finite", id));
    }
    if (model.images.contains(id)) ++usable;
  }
  if (usable < 3) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("position priors on {} registered images; 3 are needed to fix the frame", usable));
  }
  for (const auto& [id, camera] : model.cameras) {
    if (!IsProjectableModel(camera.model_id)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("camera {}: model {} is not supported by the adjustment", id,
                                   CameraModelName(camera.model_id)));
    }
  }
  if (!(options.huber_px > 0.0) || options.max_iterations < 1) {
    return MakeError(ErrorCode::kInvalidArgument, "pose prior adjustment: huber_px must be > 0, max_iterations >= 1");
  }
  return Status::Ok();
}

double PriorRms(const ColmapModel& model, const std::map<uint32_t, PositionPrior>& priors) {
  double sum = 0.0;
  size_t n = 0;
  for (const auto& [id, prior] : priors) {
    auto it = model.images.find(id);
    if (it == model.images.end()) continue;
    sum += (it->second.Center() - prior.position).squaredNorm();
    ++n;
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

// Cancels between iterations when the job is cancelled.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const Progress& progress, int max_iterations) : progress_(progress), max_(max_iterations) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    const double f = std::min(1.0, static_cast<double>(summary.iteration) / max_);
    if (!progress_.Update("pose prior adjustment", f)) {
      cancelled = true;
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool cancelled = false;

 private:
  const Progress& progress_;
  int max_;
};

// The pixel distance between where the model projects the point and where
// it was observed; nullopt behind the camera.
std::optional<double> ObservationError(const ColmapModel& model, const ColmapPoint3d& point,
                                       const ColmapTrackElement& e) {
  const ColmapImage& image = model.images.at(e.image_id);
  const ColmapCamera& camera = model.cameras.at(image.camera_id);
  const Eigen::Vector3d c = image.rotation * point.xyz + image.translation;
  double pixel[2];
  if (c.z() <= 0.0 || !ProjectNormalized(camera.model_id, camera.params.data(), c.x() / c.z(), c.y() / c.z(), pixel)) {
    return std::nullopt;
  }
  return (Eigen::Vector2d(pixel[0], pixel[1]) - image.observations.at(e.point2d_index).xy).norm();
}

// Each point's mean reprojection error, as COLMAP keeps it.
void UpdatePointErrors(ColmapModel& model) {
  for (auto& [pid, point] : model.points) {
    double sum = 0.0;
    size_t n = 0;
    for (const ColmapTrackElement& e : point.track) {
      if (auto error = ObservationError(model, point, e)) sum += *error, ++n;
    }
    point.error = n == 0 ? 0.0 : sum / static_cast<double>(n);
  }
}

}  // namespace

double ReprojectionRms(const ColmapModel& model) {
  double sum = 0.0;
  size_t n = 0;
  for (const auto& [pid, point] : model.points) {
    for (const ColmapTrackElement& e : point.track) {
      if (auto error = ObservationError(model, point, e)) sum += *error * *error, ++n;
    }
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

Result<PosePriorSummary> AdjustWithPositionPriors(ColmapModel& model, const std::map<uint32_t, PositionPrior>& priors,
                                                  const PosePriorOptions& options, const Progress& progress) {
  if (auto st = CheckInputs(model, priors, options); !st.ok()) return st.error();
  PosePriorSummary summary;
  summary.initial_reprojection_rms_px = ReprojectionRms(model);
  summary.initial_prior_rms_m = PriorRms(model, priors);

  std::map<uint32_t, PoseBlock> poses;
  for (const auto& [id, image] : model.images) {
    PoseBlock& b = poses[id];
    const Eigen::Quaterniond q = image.rotation.normalized();
    b.q[0] = q.w(), b.q[1] = q.x(), b.q[2] = q.y(), b.q[3] = q.z();
    for (int k = 0; k < 3; ++k) b.t[k] = image.translation[k];
  }
  ceres::Problem problem;
  ceres::LossFunction* huber = new ceres::HuberLoss(options.huber_px);  // owned by the problem
  for (auto& [pid, point] : model.points) {
    for (const ColmapTrackElement& e : point.track) {
      ColmapImage& image = model.images.at(e.image_id);
      ColmapCamera& camera = model.cameras.at(image.camera_id);
      PoseBlock& pose = poses.at(e.image_id);
      problem.AddResidualBlock(ReprojectionCostFor(image.observations.at(e.point2d_index).xy, camera.model_id), huber,
                               pose.q, pose.t, point.xyz.data(), camera.params.data());
      ++summary.observations;
    }
  }
  for (const auto& [id, prior] : priors) {
    auto it = poses.find(id);
    if (it == poses.end()) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CentrePriorCost, 3, 4, 3>(new CentrePriorCost(prior)),
                             nullptr, it->second.q, it->second.t);
    ++summary.priors;
  }
  for (auto& [id, pose] : poses) {
    if (problem.HasParameterBlock(pose.q)) problem.SetManifold(pose.q, new ceres::QuaternionManifold());
  }
  for (auto& [id, camera] : model.cameras) {
    if (!problem.HasParameterBlock(camera.params.data())) continue;
    if (!options.refine_intrinsics) {
      problem.SetParameterBlockConstant(camera.params.data());
    } else {
      problem.SetManifold(camera.params.data(), new ceres::SubsetManifold(static_cast<int>(camera.params.size()),
                                                                         PrincipalPointIndices(camera.model_id)));
    }
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = std::max(1, options.threads);
  solver.function_tolerance = 1e-8;
  solver.logging_type = ceres::SILENT;
  ProgressCallback callback(progress, options.max_iterations);
  solver.callbacks.push_back(&callback);
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);
  if (callback.cancelled) return MakeError(ErrorCode::kCancelled, "cancelled during the pose prior adjustment");
  if (!result.IsSolutionUsable()) {
    return MakeError(ErrorCode::kDegenerate, "pose prior adjustment failed: " + result.message);
  }
  for (auto& [id, image] : model.images) {
    const PoseBlock& b = poses.at(id);
    image.rotation = Eigen::Quaterniond(b.q[0], b.q[1], b.q[2], b.q[3]).normalized();
    image.translation = Eigen::Vector3d(b.t[0], b.t[1], b.t[2]);
  }
  UpdatePointErrors(model);
  summary.iterations = static_cast<int>(result.iterations.size());
  summary.final_reprojection_rms_px = ReprojectionRms(model);
  summary.final_prior_rms_m = PriorRms(model, priors);
  return summary;
}

}  // namespace asbuilt::reconstruction
