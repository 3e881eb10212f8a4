#include "server/handlers/reconstruct_options.h"

namespace asbuilt::handlers {
namespace {

template <typename T>
T Or(T value, T fallback) {
  return value != T{} ? value : fallback;
}

std::string CameraModelName(v1::CameraModel model) {
  switch (model) {
    case v1::CAMERA_MODEL_PINHOLE: return "PINHOLE";
    case v1::CAMERA_MODEL_RADIAL: return "RADIAL";
    case v1::CAMERA_MODEL_OPENCV: return "OPENCV";
    default: return "SIMPLE_RADIAL";
  }
}

void SetSparse(const v1::ReconstructParams& p, int threads, reconstruction::ReconstructionOptions& o) {
  reconstruction::SparseOptions& s = o.sparse;
  s.colmap.threads = threads;
  s.colmap.max_image_size = static_cast<int>(Or<uint32_t>(p.max_image_size(), 3200));
  s.colmap.max_features = static_cast<int>(Or<uint32_t>(p.max_features(), 8192));
  s.colmap.camera_model = CameraModelName(p.camera_model());
  s.colmap.spatial_max_neighbors = static_cast<int>(Or<uint32_t>(p.spatial_max_neighbors(), 30));
  s.colmap.spatial_max_distance_m = p.spatial_max_distance();
  s.exhaustive_max_images = Or<uint32_t>(p.exhaustive_max_images(), 50);
  s.auto_matcher = p.matcher() == v1::MATCHER_TYPE_AUTO;
  switch (p.matcher()) {
    case v1::MATCHER_TYPE_SPATIAL: s.colmap.matcher = reconstruction::MatcherKind::kSpatial; break;
    case v1::MATCHER_TYPE_SEQUENTIAL: s.colmap.matcher = reconstruction::MatcherKind::kSequential; break;
    default: s.colmap.matcher = reconstruction::MatcherKind::kExhaustive; break;
  }
  s.position_priors = !p.gps().no_pose_priors();
  s.alignment_max_error_m = p.gps().alignment_max_error();
  s.prior_adjustment.threads = threads;
}

void SetGps(const v1::GpsParams& gps, reconstruction::GeotagOptions& o) {
  o.ignore_gps = gps.ignore_gps();
  // 0 = trust the EXIF accuracy tags, else 2 m / 5 m; a value = that for
  // every photo.
  o.sigma_from_exif = gps.horizontal_sigma() == 0.0 && gps.vertical_sigma() == 0.0;
  o.default_horizontal_sigma_m = Or(gps.horizontal_sigma(), 2.0);
  o.default_vertical_sigma_m = Or(gps.vertical_sigma(), 5.0);
}

void SetDense(const v1::DenseParams& d, int threads, reconstruction::ReconstructionOptions& o) {
  o.dense = d.method() != v1::DENSE_METHOD_NONE;
  reconstruction::DenseOptions& x = o.dense_options;
  x.backend = d.method() == v1::DENSE_METHOD_CPU          ? reconstruction::DenseBackend::kCpu
              : d.method() == v1::DENSE_METHOD_COLMAP_CUDA ? reconstruction::DenseBackend::kColmapCuda
                                                           : reconstruction::DenseBackend::kAuto;
  x.max_image_size = static_cast<int>(Or<uint32_t>(d.max_image_size(), 1600));
  x.source_views = Or<uint32_t>(d.source_views(), 8);
  x.patch_match.window_radius = static_cast<int>(Or<uint32_t>(d.window_radius(), 5));
  x.patch_match.window_step = x.patch_match.window_radius >= 2 ? 2 : 1;
  x.patch_match.min_ncc = Or(d.min_ncc(), 0.3);
  x.fusion.min_consistent_views = static_cast<int>(Or<uint32_t>(d.min_consistent_views(), 2));
  x.fusion.max_reprojection_px = Or(d.max_reprojection_error(), 2.0);
  x.fusion.max_depth_error = Or(d.max_depth_error(), 0.01);
  x.threads = threads;
  o.output_voxel_size_m = d.output_voxel_size();
}

}  // namespace

reconstruction::ReconstructionOptions ReconstructOptionsFrom(const v1::ReconstructParams& params, int threads) {
  reconstruction::ReconstructionOptions o;
  SetSparse(params, threads, o);
  SetGps(params.gps(), o.geotags);
  SetDense(params.dense(), threads, o);
  return o;
}

}  // namespace asbuilt::handlers
