// A local East-North-Up frame on the WGS 84 ellipsoid (GeographicLib's
// LocalCartesian): x east, y north, z up, metres, double precision. The
// reconstruction's output frame, so that a cloud made from GPS-tagged photos
// is metric and tied to the earth; the origin is what the PLY "crs" comment
// and the report carry.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>

#include "core/common/error.h"
#include "core/image/exif_reader.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace asbuilt::reconstruction {

struct GeodeticPoint {
  double latitude_deg = 0.0;   // WGS 84
  double longitude_deg = 0.0;
  double height_m = 0.0;       // ellipsoidal (EXIF altitude is taken as it)
};

class EnuFrame {
 public:
  // kInvalidArgument for a non-finite or out-of-range origin.
  static Result<EnuFrame> At(const GeodeticPoint& origin);
  // The frame whose origin is the centroid of the positions (their mean on
  // the earth-centred frame, mapped back to the ellipsoid), so ENU
  // coordinates stay small and the frame's curvature error is smallest.
  // kInvalidArgument for no position, or one non-finite or out of range.
  static Result<EnuFrame> AroundCentroid(std::span<const GeodeticPoint> positions);

  Eigen::Vector3d Forward(const GeodeticPoint& point) const;
  GeodeticPoint Reverse(const Eigen::Vector3d& enu) const;
  const GeodeticPoint& origin() const { return origin_; }
  // "ENU:52.5190000000,13.4000000000,35.000" (CoordinateSystem::crs).
  std::string CrsText() const;

 private:
  explicit EnuFrame(const GeodeticPoint& origin);
  GeodeticPoint origin_;
  std::shared_ptr<const GeographicLib::LocalCartesian> projection_;
};

// The EXIF position as a geodetic point; nullopt without an altitude (a 2-D
// fix cannot constrain a camera centre in 3-D).
std::optional<GeodeticPoint> GeodeticFromExif(const image::GpsPosition& gps);

}  // namespace asbuilt::reconstruction
