#include "core/reconstruction/enu_frame.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <fmt/format.h>

#include <cmath>

namespace asbuilt::reconstruction {
namespace {

Status CheckPoint(const GeodeticPoint& p, std::string_view what) {
  if (!std::isfinite(p.latitude_deg) || !std::isfinite(p.longitude_deg) || !std::isfinite(p.height_m)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("{}: non-finite latitude, longitude or height", what));
  }
  if (std::abs(p.latitude_deg) > 90.0 || std::abs(p.longitude_deg) > 180.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: latitude {} / longitude {} out of range", what, p.latitude_deg, p.longitude_deg));
  }
  // Heights beyond +-100 km are no UAV fix; they also break the frame's
  // small-angle assumptions.
  if (std::abs(p.height_m) > 1e5) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("{}: height {} m out of range", what, p.height_m));
  }
  return Status::Ok();
}

}  // namespace

EnuFrame::EnuFrame(const GeodeticPoint& origin)
    : origin_(origin),
      projection_(std::make_shared<GeographicLib::LocalCartesian>(origin.latitude_deg, origin.longitude_deg,
                                                                  origin.height_m)) {}

Result<EnuFrame> EnuFrame::At(const GeodeticPoint& origin) {
  if (auto st = CheckPoint(origin, "ENU origin"); !st.ok()) return st.error();
  return EnuFrame(origin);
}

Result<EnuFrame> EnuFrame::AroundCentroid(std::span<const GeodeticPoint> positions) {
  if (positions.empty()) return MakeError(ErrorCode::kInvalidArgument, "ENU frame: no GPS position");
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < positions.size(); ++i) {
    if (auto st = CheckPoint(positions[i], fmt::format("GPS position {}", i)); !st.ok()) return st.error();
    Eigen::Vector3d ecef = Eigen::Vector3d::Zero();
    earth.Forward(positions[i].latitude_deg, positions[i].longitude_deg, positions[i].height_m, ecef.x(), ecef.y(),
                  ecef.z());
    sum += ecef;
  }
  const Eigen::Vector3d mean = sum / static_cast<double>(positions.size());
  GeodeticPoint origin;
  earth.Reverse(mean.x(), mean.y(), mean.z(), origin.latitude_deg, origin.longitude_deg, origin.height_m);
  return EnuFrame(origin);
}

Eigen::Vector3d EnuFrame::Forward(const GeodeticPoint& point) const {
  Eigen::Vector3d enu = Eigen::Vector3d::Zero();
  projection_->Forward(point.latitude_deg, point.longitude_deg, point.height_m, enu.x(), enu.y(), enu.z());
  return enu;
}

GeodeticPoint EnuFrame::Reverse(const Eigen::Vector3d& enu) const {
  GeodeticPoint p;
  projection_->Reverse(enu.x(), enu.y(), enu.z(), p.latitude_deg, p.longitude_deg, p.height_m);
  return p;
}

std::string EnuFrame::CrsText() const {
  return fmt::format("ENU:{:.10f},{:.10f},{:.4f}", origin_.latitude_deg, origin_.longitude_deg, origin_.height_m);
}

std::optional<GeodeticPoint> GeodeticFromExif(const image::GpsPosition& gps) {
  if (!gps.altitude_m) return std::nullopt;
  return GeodeticPoint{gps.latitude_deg, gps.longitude_deg, *gps.altitude_m};
}

}  // namespace asbuilt::reconstruction
