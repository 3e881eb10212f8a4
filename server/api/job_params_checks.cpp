#include "server/api/job_params_checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "server/api/field_checks.h"

namespace asbuilt::api {
namespace {

Error Invalid(const std::string& path, const std::string& rule) {
  return MakeError(ErrorCode::kInvalidArgument, path + ": " + rule);
}

// Ranges used by several messages.
constexpr DoubleRange kAngleOpen90{0.0, 90.0, true, true};  // (0, 90) degrees
constexpr DoubleRange kAngleUpTo45{0.0, 45.0, true};        // (0, 45] degrees

Status CheckVec3(const std::string& path, const v1::Vec3d& v) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
    return Invalid(path, "must be finite (x, y, z)");
  }
  return Status::Ok();
}

Status CheckOutliers(const std::string& path, const v1::StatisticalOutlierParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".k", p.k(), 1, 1000, "neighbours"));
  return CheckDouble(path + ".std_ratio", p.std_ratio(), {0.0, 100.0, true}, "standard deviations");
}

Status CheckNormals(const std::string& path, const v1::NormalsParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".mode", p.mode(), v1::NormalsMode_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".k", p.k(), 3, 1000, "neighbours"));
  if (p.k() != 0 && p.mode() != v1::NORMALS_MODE_KNN) return Invalid(path + ".k", "used only with mode KNN");
  if (p.mode() == v1::NORMALS_MODE_RADIUS) {
    ASBUILT_RETURN_IF_ERROR(CheckRequiredLength(path + ".radius", p.radius()));
  } else if (p.radius() != 0.0) {
    return Invalid(path + ".radius", "used only with mode RADIUS");
  }
  if (p.has_viewpoint()) ASBUILT_RETURN_IF_ERROR(CheckVec3(path + ".viewpoint", p.viewpoint()));
  return Status::Ok();
}

Status CheckDbscan(const std::string& path, const v1::DbscanParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".eps", p.eps(), {0.0, 100.0}, "m", ZeroIs::kValue));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".min_points", p.min_points(), 1, 10'000, "points"));
  // More points than any cloud the server accepts holds: a typo, not a filter.
  constexpr uint64_t kMaxPoints = 10'000'000'000;
  const uint64_t size = std::min<uint64_t>(p.min_cluster_size(), kMaxPoints + 1);
  return CheckInt(path + ".min_cluster_size", static_cast<int64_t>(size), 1, kMaxPoints, "points");
}

Status CheckRegionGrowing(const std::string& path, const v1::RegionGrowingParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".k", p.k(), 3, 1000, "neighbours"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".smoothness_deg", p.smoothness_deg(), kAngleOpen90, "deg"));
  // Surface variation l0 / (l0 + l1 + l2) of a 3x3 covariance is at most 1/3.
  return CheckDouble(path + ".curvature_threshold", p.curvature_threshold(), {0.0, 1.0 / 3.0},
                     "surface variation");
}

Status CheckGround(const std::string& path, const v1::GroundParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".seed_radius", p.seed_radius()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".band", p.band()));
  return CheckLength(path + ".ransac_threshold", p.ransac_threshold());
}

Status CheckGps(const std::string& path, const v1::GpsParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".horizontal_sigma", p.horizontal_sigma(), {0.0, 1000.0}, "m"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".vertical_sigma", p.vertical_sigma(), {0.0, 1000.0}, "m"));
  return CheckLength(path + ".alignment_max_error", p.alignment_max_error());
}

Status CheckDense(const std::string& path, const v1::DenseParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".method", p.method(), v1::DenseMethod_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".max_image_size", p.max_image_size(), 64, 16384, "px"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".source_views", p.source_views(), 1, 64, "views"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".window_radius", p.window_radius(), 1, 32, "px"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".min_ncc", p.min_ncc(), {-1.0, 1.0, true, true}, "NCC"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".min_consistent_views", p.min_consistent_views(), 1, 64, "views"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".max_reprojection_error", p.max_reprojection_error(),
                                      {0.0, 100.0, true}, "px"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".max_depth_error", p.max_depth_error(), {0.0, 1.0, true, true},
                                      "relative"));
  return CheckLength(path + ".output_voxel_size", p.output_voxel_size());
}

Status CheckAutoPipes(const std::string& path, const v1::AutoPipeParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".min_radius", p.min_radius()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".max_radius", p.max_radius()));
  // Compare the radii that will be used, defaults included (0.005 m, 0.65 m).
  const double min_radius = p.min_radius() != 0.0 ? p.min_radius() : 0.005;
  const double max_radius = p.max_radius() != 0.0 ? p.max_radius() : 0.65;
  if (!(min_radius < max_radius)) {
    return Invalid(path + ".min_radius", fmt::format("must be < max_radius ({:g} m{}), got {:g}", max_radius,
                                                     p.max_radius() == 0.0 ? ", the default" : "", min_radius));
  }
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".distance_threshold", p.distance_threshold()));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".normal_threshold_deg", p.normal_threshold_deg(), kAngleOpen90, "deg"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".min_support", p.min_support(), 10, 1'000'000'000, "points"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".merge_angle_deg", p.merge_angle_deg(), kAngleUpTo45, "deg"));
  return CheckLength(path + ".merge_distance", p.merge_distance());
}

Status CheckTolerances(const std::string& path, const v1::ToleranceTable& table) {
  ASBUILT_RETURN_IF_ERROR(CheckText(path + ".standard", table.standard(), 255, false));
  for (int i = 0; i < table.rules_size(); ++i) {
    const v1::ToleranceRule& rule = table.rules(i);
    const std::string at = path + ".rules[" + std::to_string(i) + "]";
    ASBUILT_RETURN_IF_ERROR(CheckEnum(at + ".kind", rule.kind(), v1::DimensionKind_IsValid));
    if (rule.kind() == v1::DIMENSION_KIND_UNSPECIFIED) {
      return Invalid(at + ".kind", "required (EDGE_LENGTH, FACE_DISTANCE or ANGLE)");
    }
    const bool angle = rule.kind() == v1::DIMENSION_KIND_ANGLE;
    const DoubleRange range{0.0, angle ? 180.0 : kMaxLength};
    const std::string_view unit = angle ? "deg" : "m";
    ASBUILT_RETURN_IF_ERROR(CheckDouble(at + ".up_to", rule.up_to(), range, unit));
    ASBUILT_RETURN_IF_ERROR(CheckDouble(at + ".plus", rule.plus(), range, unit, ZeroIs::kValue));
    ASBUILT_RETURN_IF_ERROR(CheckDouble(at + ".minus", rule.minus(), range, unit, ZeroIs::kValue));
    if (rule.plus() == 0.0 && rule.minus() == 0.0) {
      return Invalid(at, "plus and minus are both 0: every measured value would fail");
    }
  }
  return Status::Ok();
}

Status CheckRegistration(const std::string& path, const v1::RegistrationParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".mode", p.mode(), v1::RegistrationMode_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".normal_radius", p.normal_radius()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".feature_radius", p.feature_radius()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".max_correspondence_distance", p.max_correspondence_distance()));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".global_iterations", p.global_iterations(), 1, 10'000'000, "iterations"));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".icp_max_correspondence_distance",
                                      p.icp_max_correspondence_distance()));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".icp_max_iterations", p.icp_max_iterations(), 1, 10'000, "iterations"));
  return CheckDouble(path + ".icp_relative_rmse", p.icp_relative_rmse(), {0.0, 1.0, true, true}, "relative");
}

}  // namespace

Status CheckJobInput(const std::string& path, const v1::JobInput& input) {
  switch (input.source_case()) {
    case v1::JobInput::kDatasetId:
      return CheckId(path + ".dataset_id", input.dataset_id());
    case v1::JobInput::kArtifact:
      ASBUILT_RETURN_IF_ERROR(CheckId(path + ".artifact.job_id", input.artifact().job_id()));
      return CheckArtifactName(path + ".artifact.artifact_name", input.artifact().artifact_name());
    case v1::JobInput::SOURCE_NOT_SET:
      break;
  }
  return Invalid(path, "must name a dataset_id or an artifact (job_id + artifact_name)");
}

Status CheckReconstructParams(const std::string& path, const v1::ReconstructParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".matcher", p.matcher(), v1::MatcherType_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".exhaustive_max_images", p.exhaustive_max_images(), 2, 100'000, "images"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".spatial_max_neighbors", p.spatial_max_neighbors(), 1, 1000, "images"));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".spatial_max_distance", p.spatial_max_distance()));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".max_image_size", p.max_image_size(), 64, 16384, "px"));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".max_features", p.max_features(), 100, 100'000, "features"));
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".camera_model", p.camera_model(), v1::CameraModel_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckGps(path + ".gps", p.gps()));
  if (p.gps().ignore_gps() && p.matcher() == v1::MATCHER_TYPE_SPATIAL) {
    return Invalid(path + ".matcher", "SPATIAL matching needs GPS, but gps.ignore_gps is set");
  }
  return CheckDense(path + ".dense", p.dense());
}

Status CheckPreprocessParams(const std::string& path, const v1::PreprocessParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".duplicate_tolerance", p.duplicate_tolerance()));
  if (p.duplicate_tolerance() != 0.0 && !p.remove_duplicates()) {
    return Invalid(path + ".duplicate_tolerance", "set, but remove_duplicates is false");
  }
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".voxel_size", p.voxel_size()));
  ASBUILT_RETURN_IF_ERROR(CheckOutliers(path + ".outliers", p.outliers()));
  if (p.has_outliers() && !p.remove_outliers()) {
    return Invalid(path + ".outliers", "set, but remove_outliers is false");
  }
  ASBUILT_RETURN_IF_ERROR(CheckNormals(path + ".normals", p.normals()));
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".output_format", p.output_format(), v1::CloudFormat_IsValid));
  const bool any_step = p.drop_non_finite() || p.remove_duplicates() || p.voxel_size() > 0.0 ||
                        p.remove_outliers() || p.normals().mode() != v1::NORMALS_MODE_NONE ||
                        p.morton_sort() || p.output_format() != v1::CLOUD_FORMAT_PLY;
  if (!any_step) {
    return Invalid(path, "no step enabled (set drop_non_finite, remove_duplicates, voxel_size, "
                         "remove_outliers, normals.mode, morton_sort or output_format)");
  }
  return Status::Ok();
}

Status CheckSegmentParams(const std::string& path, const v1::SegmentParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".method", p.method(), v1::SegmentMethod_IsValid));
  ASBUILT_RETURN_IF_ERROR(CheckRegionGrowing(path + ".region_growing", p.region_growing()));
  ASBUILT_RETURN_IF_ERROR(CheckNormals(path + ".normals", p.normals()));
  ASBUILT_RETURN_IF_ERROR(CheckDbscan(path + ".dbscan", p.dbscan()));
  ASBUILT_RETURN_IF_ERROR(CheckGround(path + ".ground", p.ground()));
  return CheckDbscan(path + ".component", p.component());
}

Status CheckFitPipesParams(const std::string& path, const v1::FitPipesParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".neighborhood_radius", p.neighborhood_radius()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".band_width", p.band_width()));
  ASBUILT_RETURN_IF_ERROR(CheckInt(path + ".max_axis_iterations", p.max_axis_iterations(), 1, 1000, "iterations"));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".axis_convergence_deg", p.axis_convergence_deg(), {0.0, 10.0, true},
                                      "deg"));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".robust_loss_scale", p.robust_loss_scale()));
  if (p.has_site_catalog()) {
    ASBUILT_RETURN_IF_ERROR(CheckJobInput(path + ".site_catalog", p.site_catalog()));
  } else if (p.site_catalog_only()) {
    return Invalid(path + ".site_catalog_only", "set, but no site_catalog is given");
  }
  for (int i = 0; i < p.standards_size(); ++i) {
    ASBUILT_RETURN_IF_ERROR(CheckText(path + ".standards[" + std::to_string(i) + "]", p.standards(i), 64, true));
  }
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".snap_tolerance", p.snap_tolerance(), {0.0, 1.0, true}, "m"));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".gap_threshold", p.gap_threshold()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".min_segment_length", p.min_segment_length()));
  return CheckAutoPipes(path + ".automatic", p.automatic());
}

Status CheckMeasureParams(const std::string& path, const v1::MeasureParams& p) {
  ASBUILT_RETURN_IF_ERROR(CheckGround(path + ".ground", p.ground()));
  ASBUILT_RETURN_IF_ERROR(CheckDbscan(path + ".component", p.component()));
  ASBUILT_RETURN_IF_ERROR(CheckNormals(path + ".normals", p.normals()));
  ASBUILT_RETURN_IF_ERROR(CheckRegionGrowing(path + ".planes", p.planes()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".plane_distance_threshold", p.plane_distance_threshold()));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".coplanar_angle_deg", p.coplanar_angle_deg(), kAngleUpTo45, "deg"));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".coplanar_distance", p.coplanar_distance()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".adjacency_distance", p.adjacency_distance()));
  ASBUILT_RETURN_IF_ERROR(CheckDouble(path + ".parallel_tolerance_deg", p.parallel_tolerance_deg(), kAngleUpTo45,
                                      "deg"));
  if (p.has_design()) ASBUILT_RETURN_IF_ERROR(CheckJobInput(path + ".design", p.design()));
  ASBUILT_RETURN_IF_ERROR(CheckTolerances(path + ".tolerances", p.tolerances()));
  if (p.tolerances().rules_size() > 0 && !p.has_design()) {
    return Invalid(path + ".tolerances", "given, but there is no design to compare with");
  }
  return Status::Ok();
}

Status CheckBimUpdateParams(const std::string& path, const v1::BimUpdateParams& p) {
  if (!p.has_design()) return Invalid(path + ".design", "required (a DESIGN_MODEL dataset or artifact)");
  ASBUILT_RETURN_IF_ERROR(CheckJobInput(path + ".design", p.design()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".voxel_size", p.voxel_size()));
  ASBUILT_RETURN_IF_ERROR(CheckOutliers(path + ".outliers", p.outliers()));
  if (p.has_outliers() && p.skip_outlier_removal()) {
    return Invalid(path + ".outliers", "set, but skip_outlier_removal is true");
  }
  ASBUILT_RETURN_IF_ERROR(CheckRegistration(path + ".registration", p.registration()));
  ASBUILT_RETURN_IF_ERROR(CheckDbscan(path + ".instances", p.instances()));
  ASBUILT_RETURN_IF_ERROR(CheckLength(path + ".match_max_distance", p.match_max_distance()));
  return CheckDouble(path + ".size_tolerance", p.size_tolerance(), {0.0, 1.0, true}, "relative");
}

}  // namespace asbuilt::api
