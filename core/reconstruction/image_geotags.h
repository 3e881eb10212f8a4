// The photos of a reconstruction and where the GPS says each was taken:
// EXIF read once per image (core/image/exif_reader.h), positions mapped to
// an ENU frame around the set's centroid, and the accuracy each position is
// trusted to (EXIF GPSHPositioningError when present, else the caller's
// default). Images without a 3-D fix are listed, not refused: the set can
// still be reconstructed, only its scale is then unknown when too few have one.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/image/exif_reader.h"
#include "core/reconstruction/enu_frame.h"

namespace asbuilt::reconstruction {

struct GeotagOptions {
  double default_horizontal_sigma_m = 2.0;  // used when the EXIF has no accuracy tag
  double default_vertical_sigma_m = 5.0;
  bool sigma_from_exif = true;  // false: the defaults for every image, whatever the EXIF says
  bool ignore_gps = false;  // treat every image as untagged
};

struct ImageGeotag {
  std::filesystem::path file;
  std::string name;  // file name, how reports and COLMAP call it
  image::ExifInfo exif;
  std::optional<GeodeticPoint> geodetic;  // a 3-D GPS fix
  Eigen::Vector3d enu = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double horizontal_sigma_m = 0.0;
  double vertical_sigma_m = 0.0;
  bool has_position() const { return geodetic.has_value(); }
};

struct GeotagSet {
  std::vector<ImageGeotag> images;        // in the order given
  std::optional<EnuFrame> frame;          // when any image has a position
  std::vector<std::string> without_gps;   // names of images without a 3-D fix
  size_t with_gps() const { return images.size() - without_gps.size(); }
};

// Reads every file's EXIF. kInvalidArgument for no file or two files of the
// same name (COLMAP keys images by name); a corrupt or non-image file is the
// reader's kInvalidData naming it; kCancelled when progress says so.
Result<GeotagSet> ReadGeotags(const std::vector<std::filesystem::path>& files, const GeotagOptions& options,
                              const Progress& progress = {});

}  // namespace asbuilt::reconstruction
