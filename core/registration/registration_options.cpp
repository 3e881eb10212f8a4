#include "core/registration/registration_options.h"

#include <fmt/format.h>

#include <cmath>

namespace asbuilt::registration {

namespace {

// A length that is 0 (default) or within [lo, hi].
Status LengthOrZero(double value, double lo, double hi, std::string_view name) {
  if (std::isfinite(value) && (value == 0.0 || (value >= lo && value <= hi))) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("registration option {} must be 0 (default) or in [{}, {}] m, got {}", name, lo, hi, value));
}

Status InRange(double value, double lo, double hi, std::string_view name) {
  if (std::isfinite(value) && value >= lo && value <= hi) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("registration option {} must be in [{}, {}], got {}", name, lo, hi, value));
}

Status CheckAll(const RegistrationOptions& o) {
  const Status checks[] = {
      LengthOrZero(o.feature_voxel_size, 0.001, 10.0, "feature_voxel_size"),
      InRange(static_cast<double>(o.max_feature_points), 100, 1e7, "max_feature_points"),
      LengthOrZero(o.normal_radius, 0.001, 100.0, "normal_radius"),
      LengthOrZero(o.feature_radius, 0.001, 100.0, "feature_radius"),
      LengthOrZero(o.max_correspondence_distance, 0.0001, 100.0, "max_correspondence_distance"),
      InRange(o.global_iterations, 0, 1e7, "global_iterations"),
      InRange(o.fgr_tuple_scale, 0.5, 0.999, "fgr_tuple_scale"),
      InRange(static_cast<double>(o.fgr_max_tuples), 1, 1e6, "fgr_max_tuples"),
      LengthOrZero(o.icp_max_correspondence_distance, 0.001, 100.0, "icp_max_correspondence_distance"),
      InRange(o.icp_min_correspondence_distance, 0.001, 100.0, "icp_min_correspondence_distance"),
      InRange(o.icp_max_iterations, 0, 10000, "icp_max_iterations"),
      InRange(o.icp_relative_rmse, 0.0, 0.999999, "icp_relative_rmse"),
      InRange(o.icp_voxel_size, 0.001, 1.0, "icp_voxel_size"),
      InRange(o.design_spacing, 0.001, 1.0, "design_spacing"),
      InRange(static_cast<double>(o.max_icp_points), 100, 1e8, "max_icp_points"),
      InRange(o.min_overlap_fraction, 0.0, 1.0, "min_overlap_fraction"),
      InRange(o.threads, 0, 1024, "threads"),
  };
  for (const Status& s : checks) {
    if (!s) return s;
  }
  if (!o.initial_scan_to_design.matrix().allFinite() ||
      !(o.initial_scan_to_design.linear().transpose() * o.initial_scan_to_design.linear())
           .isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "registration option initial_scan_to_design must be a finite rigid transform");
  }
  const uint8_t mode = static_cast<uint8_t>(o.mode);
  if (mode > static_cast<uint8_t>(RegistrationMode::kNone)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("registration option mode {} is unknown", mode));
  }
  return Status::Ok();
}

}  // namespace

Result<ResolvedOptions> ResolveOptions(const RegistrationOptions& options) {
  if (Status s = CheckAll(options); !s) return s.error();
  ResolvedOptions r;
  r.raw = options;
  const bool ransac = options.mode == RegistrationMode::kRansacIcp;
  r.global_iterations = options.global_iterations > 0 ? static_cast<int>(options.global_iterations)
                                                      : (ransac ? 100000 : 64);
  r.icp_max_distance = options.icp_max_correspondence_distance > 0.0 ? options.icp_max_correspondence_distance : 0.3;
  if (r.icp_max_distance < options.icp_min_correspondence_distance) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("registration option icp_max_correspondence_distance ({} m) is below "
                                 "icp_min_correspondence_distance ({} m)",
                                 r.icp_max_distance, options.icp_min_correspondence_distance));
  }
  r.icp_max_iterations = options.icp_max_iterations > 0 ? static_cast<int>(options.icp_max_iterations) : 50;
  r.icp_relative_rmse = options.icp_relative_rmse > 0.0 ? options.icp_relative_rmse : 1e-6;
  return r;
}

FeatureScale ForFeatureVoxel(const RegistrationOptions& options, double voxel) {
  FeatureScale s;
  s.voxel = voxel;
  s.normal_radius = options.normal_radius > 0.0 ? options.normal_radius : 2.0 * voxel;
  s.feature_radius = options.feature_radius > 0.0 ? options.feature_radius : 5.0 * voxel;
  s.global_distance = options.max_correspondence_distance > 0.0 ? options.max_correspondence_distance : 1.5 * voxel;
  return s;
}

}  // namespace asbuilt::registration
