#include "server/handlers/preprocess_plan.h"

#include <cmath>

#include "asbuilt/v1/job_params.pb.h"

namespace asbuilt::handlers {
namespace {

constexpr const char* kField = "params.preprocess";

Error UnknownEnum(const std::string& field, int value) {
  return MakeError(ErrorCode::kInvalidArgument,
                   std::string(kField) + "." + field + ": unknown value " + std::to_string(value));
}

Status PlanNormals(const v1::NormalsParams& params, PreprocessPlan& plan) {
  using Mode = NeighborhoodOptions::Mode;
  NeighborhoodOptions& nb = plan.options.normals.neighborhood;
  switch (params.mode()) {
    case v1::NORMALS_MODE_NONE:
      plan.normals_mode = "none";
      return Status::Ok();
    case v1::NORMALS_MODE_AUTO:
      plan.normals_mode = "auto";
      nb.mode = Mode::kAuto;
      break;
    case v1::NORMALS_MODE_KNN:
      plan.normals_mode = "knn";
      nb.mode = Mode::kKnn;
      nb.k = params.k() != 0 ? params.k() : kDefaultNormalK;
      break;
    case v1::NORMALS_MODE_RADIUS:
      plan.normals_mode = "radius";
      nb.mode = Mode::kRadius;
      nb.radius = params.radius();
      break;
    default:
      return UnknownEnum("normals.mode", params.mode());
  }
  plan.options.estimate_normals = true;
  if (params.has_viewpoint()) {
    const v1::Vec3d& v = params.viewpoint();
    plan.options.normals.viewpoint = Eigen::Vector3d(v.x(), v.y(), v.z());
  }
  return Status::Ok();
}

Status PlanFormat(v1::CloudFormat format, PreprocessPlan& plan) {
  switch (format) {
    case v1::CLOUD_FORMAT_PLY: plan.extension = "ply"; return Status::Ok();
    case v1::CLOUD_FORMAT_LAS: plan.extension = "las"; return Status::Ok();
    case v1::CLOUD_FORMAT_PCD: plan.extension = "pcd"; return Status::Ok();
    default: return UnknownEnum("output_format", format);
  }
}

}  // namespace

Result<PreprocessPlan> PlanPreprocess(const v1::PreprocessParams& params, int threads) {
  PreprocessPlan plan;
  PreprocessOptions& o = plan.options;
  o.threads = threads;
  o.drop_non_finite = params.drop_non_finite();
  o.remove_duplicates = params.remove_duplicates();
  o.duplicates.tolerance = params.duplicate_tolerance();  // 0: FindNearDuplicates derives it
  // A negative or NaN size would silently turn the grid off.
  if (!(params.voxel_size() >= 0.0) || !std::isfinite(params.voxel_size())) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string(kField) + ".voxel_size: must be a finite length >= 0 (m)");
  }
  o.voxel_size = params.voxel_size();
  o.remove_outliers = params.remove_outliers();
  o.outliers.k = params.outliers().k() != 0 ? params.outliers().k() : kDefaultOutlierK;
  o.outliers.std_ratio = params.outliers().std_ratio() != 0.0 ? params.outliers().std_ratio() : kDefaultOutlierStdRatio;
  o.morton_sort = params.morton_sort();
  if (Status s = PlanNormals(params.normals(), plan); !s.ok()) return s.error();
  if (Status s = PlanFormat(params.output_format(), plan); !s.ok()) return s.error();
  return plan;
}

}  // namespace asbuilt::handlers
