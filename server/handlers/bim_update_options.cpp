#include "server/handlers/bim_update_options.h"

#include "asbuilt/v1/job_params.pb.h"

namespace asbuilt::handlers {
namespace {

registration::RegistrationMode ModeFrom(v1::RegistrationMode mode) {
  switch (mode) {
    case v1::REGISTRATION_MODE_RANSAC_ICP: return registration::RegistrationMode::kRansacIcp;
    case v1::REGISTRATION_MODE_ICP_ONLY: return registration::RegistrationMode::kIcpOnly;
    case v1::REGISTRATION_MODE_NONE: return registration::RegistrationMode::kNone;
    default: return registration::RegistrationMode::kFgrIcp;
  }
}

}  // namespace

bim::BimUpdateOptions BimUpdateOptionsFrom(const v1::BimUpdateParams& p, int threads) {
  bim::BimUpdateOptions o;
  o.threads = threads;
  o.voxel_size = p.voxel_size() > 0 ? p.voxel_size() : 0.01;
  o.remove_outliers = !p.skip_outlier_removal();
  if (p.outliers().k() > 0) o.outlier_k = p.outliers().k();
  if (p.outliers().std_ratio() > 0) o.outlier_std_ratio = p.outliers().std_ratio();
  // Registration: the core's zeros are the proto's defaults.
  const v1::RegistrationParams& r = p.registration();
  o.registration.mode = ModeFrom(r.mode());
  o.registration.normal_radius = r.normal_radius();
  o.registration.feature_radius = r.feature_radius();
  o.registration.max_correspondence_distance = r.max_correspondence_distance();
  o.registration.global_iterations = r.global_iterations();
  o.registration.icp_max_correspondence_distance = r.icp_max_correspondence_distance();
  o.registration.icp_max_iterations = r.icp_max_iterations();
  o.registration.icp_relative_rmse = r.icp_relative_rmse();
  o.extraction.eps_m = p.instances().eps();
  o.extraction.min_points = p.instances().min_points();
  o.extraction.min_cluster_size = p.instances().min_cluster_size();
  if (p.match_max_distance() > 0) o.match.max_distance = p.match_max_distance();
  if (p.size_tolerance() > 0) o.match.size_tolerance = p.size_tolerance();
  return o;
}

}  // namespace asbuilt::handlers
