#include "core/geometry/finite_check.h"

#include <string>

namespace asbuilt {

Status RequireFinitePositions(const PointCloud& cloud, std::string_view operation) {
  const auto& pts = cloud.positions();
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidData, std::string(operation) + ": point " +
                                                    std::to_string(i) + " has a NaN/Inf coordinate");
    }
  }
  return Status::Ok();
}

}  // namespace asbuilt
