#include "core/io/base/local_frame_builder.h"

#include <cmath>
#include <sstream>

namespace asbuilt::io {

Eigen::Vector3d LocalFrameBuilder::OriginNear(const Eigen::Vector3d& p) {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    // Offsets below 1 km keep ~0.06 mm in float: no origin needed there.
    if (std::abs(p[i]) > 1024.0) origin[i] = std::round(p[i] / 100.0) * 100.0;
  }
  return origin;
}

LocalFrameBuilder::LocalFrameBuilder(PointCloud& cloud,
                                     std::optional<Eigen::Vector3d> expected_center)
    : cloud_(cloud) {
  if (expected_center && expected_center->allFinite() && cloud_.empty()) {
    cloud_.SetOrigin(OriginNear(*expected_center));
    origin_set_ = true;
  }
}

Status LocalFrameBuilder::Add(const Eigen::Vector3d& global, const FileReader& reader,
                              uint64_t at) {
  if (!origin_set_) {
    if (cloud_.empty()) cloud_.SetOrigin(OriginNear(global));
    origin_set_ = true;
  }
  if (!cloud_.FitsLocal(global)) {
    std::ostringstream msg;
    msg.precision(3);
    msg << std::fixed << "point (" << global.x() << ", " << global.y() << ", " << global.z()
        << ") lies more than " << kMaxLocalOffset << " m from the cloud's origin ("
        << cloud_.origin().x() << ", " << cloud_.origin().y() << ", " << cloud_.origin().z()
        << "); a cloud must fit in a 16 km box to keep 1 mm precision";
    return reader.ErrorAt(at, msg.str());
  }
  cloud_.AddGlobal(global);
  return Status::Ok();
}

}  // namespace asbuilt::io
