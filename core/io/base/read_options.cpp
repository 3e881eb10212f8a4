#include "core/io/base/read_options.h"

#include <cmath>

namespace asbuilt::io {

Status CheckWritable(const std::string& path, const PointCloud& cloud) {
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidArgument, path + ": the cloud has no points");
  if (Status s = cloud.Validate(); !s.ok()) {
    return MakeError(ErrorCode::kInvalidArgument, path + ": " + s.error().message);
  }
  return Status::Ok();
}

bool NeedsDoubleCoordinates(const PointCloud& cloud) {
  if (cloud.empty()) return false;
  const Bounds3d b = cloud.GlobalBounds();
  // float32 keeps <= 0.49 mm rounding below 8192 m in magnitude.
  return b.min.cwiseAbs().maxCoeff() > kMaxLocalOffset ||
         b.max.cwiseAbs().maxCoeff() > kMaxLocalOffset;
}

bool UseDoubleCoordinates(const PointCloud& cloud, CoordinatePrecision precision) {
  switch (precision) {
    case CoordinatePrecision::kFloat32: return false;
    case CoordinatePrecision::kFloat64: return true;
    case CoordinatePrecision::kAuto: break;
  }
  return NeedsDoubleCoordinates(cloud);
}

}  // namespace asbuilt::io
