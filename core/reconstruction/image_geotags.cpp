#include "core/reconstruction/image_geotags.h"

#include <fmt/format.h>

#include <set>

namespace asbuilt::reconstruction {
namespace {

Status CheckOptions(const GeotagOptions& o) {
  if (!(o.default_horizontal_sigma_m > 0.0) || !(o.default_vertical_sigma_m > 0.0) ||
      !std::isfinite(o.default_horizontal_sigma_m) || !std::isfinite(o.default_vertical_sigma_m)) {
    return MakeError(ErrorCode::kInvalidArgument, "GPS sigmas must be finite and positive");
  }
  return Status::Ok();
}

// EXIF GPSHPositioningError is a horizontal 1-sigma; receivers that write
// it (RTK drones) rarely write a vertical one, and a GNSS height is about
// 1.5x worse than its horizontal position.
void SetSigmas(const GeotagOptions& options, ImageGeotag& tag) {
  if (options.sigma_from_exif && tag.exif.gps_horizontal_error_m && *tag.exif.gps_horizontal_error_m > 0.0) {
    tag.horizontal_sigma_m = *tag.exif.gps_horizontal_error_m;
    tag.vertical_sigma_m = 1.5 * tag.horizontal_sigma_m;
  } else {
    tag.horizontal_sigma_m = options.default_horizontal_sigma_m;
    tag.vertical_sigma_m = options.default_vertical_sigma_m;
  }
}

}  // namespace

Result<GeotagSet> ReadGeotags(const std::vector<std::filesystem::path>& files, const GeotagOptions& options,
                              const Progress& progress) {
  if (auto st = CheckOptions(options); !st.ok()) return st.error();
  if (files.empty()) return MakeError(ErrorCode::kInvalidArgument, "no image given");
  GeotagSet set;
  std::set<std::string> names;
  std::vector<GeodeticPoint> positions;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!progress.Update("read EXIF", static_cast<double>(i) / files.size())) {
      return MakeError(ErrorCode::kCancelled, "cancelled while reading EXIF");
    }
    ImageGeotag tag;
    tag.file = files[i];
    tag.name = files[i].filename().string();
    if (!names.insert(tag.name).second) {
      return MakeError(ErrorCode::kInvalidArgument, fmt::format("two images named {}", tag.name));
    }
    auto exif = image::ReadExifFile(files[i]);
    if (!exif.ok()) return exif.error();
    tag.exif = std::move(*exif);
    if (!options.ignore_gps && tag.exif.gps) tag.geodetic = GeodeticFromExif(*tag.exif.gps);
    SetSigmas(options, tag);
    if (tag.geodetic) {
      positions.push_back(*tag.geodetic);
    } else {
      set.without_gps.push_back(tag.name);
    }
    set.images.push_back(std::move(tag));
  }
  if (!positions.empty()) {
    auto frame = EnuFrame::AroundCentroid(positions);
    if (!frame.ok()) return frame.error();
    set.frame = std::move(*frame);
    for (ImageGeotag& tag : set.images) {
      if (tag.geodetic) tag.enu = set.frame->Forward(*tag.geodetic);
    }
  }
  return set;
}

}  // namespace asbuilt::reconstruction
