#include "core/geometry/neighborhood.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asbuilt {

double AutoRadius(const CloudScale& scale, double target_normal_error_deg) {
  const double err = target_normal_error_deg * std::numbers::pi / 180.0;
  const double noise_radius =
      std::sqrt(2.0 * scale.noise * scale.spacing / (std::sqrt(std::numbers::pi) * err));
  return std::max(3.0 * scale.spacing, noise_radius);
}

Status ValidateNeighborhood(const NeighborhoodOptions& o) {
  using Mode = NeighborhoodOptions::Mode;
  if (o.mode == Mode::kKnn && (o.k < 3 || o.k > 10000)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighborhood.k must be in [3, 10000], got " + std::to_string(o.k));
  }
  if (o.mode == Mode::kRadius && !(o.radius > 0.0 && std::isfinite(o.radius))) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighborhood.radius must be a positive length, got " + std::to_string(o.radius));
  }
  if (o.mode != Mode::kKnn && (o.max_neighbors < 3 || o.max_neighbors > 100000)) {
    return MakeError(ErrorCode::kInvalidArgument, "neighborhood.max_neighbors must be in [3, 100000], got " +
                                                      std::to_string(o.max_neighbors));
  }
  if (o.min_neighbors < 3) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighborhood.min_neighbors must be >= 3, got " + std::to_string(o.min_neighbors));
  }
  if (o.sparse_fallback_k < 0 || o.sparse_fallback_k > 10000) {
    return MakeError(ErrorCode::kInvalidArgument, "neighborhood.sparse_fallback_k must be in [0, 10000]");
  }
  if (o.mode == Mode::kAuto && !(o.target_normal_error_deg > 0.0 && o.target_normal_error_deg < 45.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighborhood.target_normal_error_deg must be in (0, 45)");
  }
  return Status::Ok();
}

}  // namespace asbuilt
