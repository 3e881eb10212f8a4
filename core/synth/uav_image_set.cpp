#include "core/synth/uav_image_set.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "core/synth/exif_block_writer.h"
#include "core/synth/jpeg_exif_writer.h"
#include "core/synth/rng.h"
#include "core/synth/scene.h"
#include "core/synth/truth_json.h"
#include "core/synth/uav_cameras_json.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

Error Bad(const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "uav image set: " + what); }

Status ValidateOptions(const UavImageSetOptions& o) {
  const GeodeticPosition& s = o.site_origin;
  if (!(std::abs(s.latitude_deg) <= 89.0)) return Bad("site_origin latitude must be in [-89, 89]");
  if (!(std::abs(s.longitude_deg) <= 180.0)) return Bad("site_origin longitude must be in [-180, 180]");
  if (!(std::abs(s.height_m) <= 1e4)) return Bad("site_origin height must be within 10 km");
  if (!(o.gps.horizontal_sigma_m >= 0.0) || !(o.gps.vertical_sigma_m >= 0.0) ||
      !std::isfinite(o.gps.horizontal_sigma_m) || !std::isfinite(o.gps.vertical_sigma_m)) {
    return Bad("gps noise sigmas must be finite and >= 0");
  }
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) return Bad("jpeg_quality must be in [1, 100]");
  if (o.seconds_per_photo < 0) return Bad("seconds_per_photo must be >= 0");
  for (const char c : o.file_prefix) {
    if (c == '/' || c == '\\' || c == '\0') return Bad("file_prefix must not contain a path separator");
  }
  return Status::Ok();
}

// The EXIF time of photo i: start_time + i * step, in the camera's clock (no time zone).
Result<std::string> PhotoTime(const std::string& start, int64_t offset_s) {
  std::tm tm{};
  if (start.size() != 19 || std::sscanf(start.c_str(), "%4d:%2d:%2d %2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                                        &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6) {
    return Bad("start_time '" + start + "' is not YYYY:MM:DD HH:MM:SS");
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm) + offset_s;
  std::tm out{};
  gmtime_r(&t, &out);
  if (out.tm_year + 1900 < 1900 || out.tm_year + 1900 > 9999) return Bad("photo time beyond year 9999");
  char text[32];
  std::strftime(text, sizeof(text), "%Y:%m:%d %H:%M:%S", &out);
  return std::string(text);
}

// A camera centre inside a solid sees the inside of its faces in nearly
// every direction: the first hits of rays in 26 directions are back faces.
std::optional<int32_t> EnclosingObject(const Scene& scene, const Vector3d& centre) {
  int back = 0, rays = 0;
  std::vector<int> votes(scene.objects().size(), 0);
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        Ray ray;
        ray.origin = centre;
        ray.direction = Vector3d(dx, dy, dz).normalized();
        ++rays;
        const auto hit = scene.Intersect(ray);
        if (hit && hit->normal.dot(ray.direction) > 0.0) {
          ++back;
          ++votes[static_cast<size_t>(hit->object_id)];
        }
      }
    }
  }
  if (back * 4 < rays * 3) return std::nullopt;
  return static_cast<int32_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

std::string FileName(const std::string& prefix, size_t index, size_t count) {
  const std::string number = std::to_string(index + 1);
  const size_t width = std::max<size_t>(4, std::to_string(count).size());
  return prefix + std::string(width - number.size(), '0') + number + ".jpg";
}

std::string Format(const Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return text;
}

// The cameras, checked: above the ground, not inside an object.
Result<std::vector<UavImageRecord>> PlanRecords(const Scene& scene, const FlightPlan& plan,
                                                const UavImageSetOptions& o, const CameraIntrinsics& intrinsics) {
  std::vector<UavImageRecord> records;
  for (size_t i = 0; i < plan.poses.size(); ++i) {
    const FlightPose& p = plan.poses[i];
    const std::string photo = "photo " + std::to_string(i + 1);
    if (!p.centre.allFinite() || !std::isfinite(p.yaw_deg) || !std::isfinite(p.pitch_deg) || !std::isfinite(p.roll_deg)) {
      return Bad(photo + ": pose is not finite");
    }
    if (p.centre.z() <= scene.ground_z()) {
      return Bad(photo + ": camera centre " + Format(p.centre) + " is not above the ground (z = " +
                 std::to_string(scene.ground_z()) + ")");
    }
    if (auto inside = EnclosingObject(scene, p.centre)) {
      return Bad(photo + ": camera centre " + Format(p.centre) + " is inside object " + std::to_string(*inside) +
                 " '" + scene.object(*inside).truth.name + "'");
    }
    UavImageRecord r;
    r.file = "images/" + FileName(o.file_prefix, i, plan.poses.size());
    r.leg = p.leg;
    r.camera = {intrinsics, PoseFromYawPitchRoll(p.centre, p.yaw_deg, p.pitch_deg, p.roll_deg)};
    r.yaw_deg = p.yaw_deg;
    r.pitch_deg = p.pitch_deg;
    r.roll_deg = p.roll_deg;
    auto time = PhotoTime(o.start_time, static_cast<int64_t>(i) * o.seconds_per_photo);
    if (!time.ok()) return time.error();
    r.date_time = *time;
    records.push_back(std::move(r));
  }
  return records;
}

void AddGps(std::vector<UavImageRecord>& records, const UavImageSetOptions& o, uint64_t seed) {
  Rng rng(DeriveSeed(seed, 0x677073ULL));  // one stream, photos in order
  for (UavImageRecord& r : records) {
    const Vector3d centre = r.camera.pose.Centre();
    const Vector3d noise(rng.Normal(0.0, o.gps.horizontal_sigma_m), rng.Normal(0.0, o.gps.horizontal_sigma_m),
                         rng.Normal(0.0, o.gps.vertical_sigma_m));
    r.true_position = LocalToGeodetic(o.site_origin, centre);
    r.gps_local = centre + noise;
    r.gps_position = LocalToGeodetic(o.site_origin, r.gps_local);
  }
}

// (-180, 180], the range DJI writes yaw in.
double WrapDegrees(double degrees) {
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped <= -180.0) wrapped += 360.0;
  if (wrapped > 180.0) wrapped -= 360.0;
  return wrapped;
}

ExifTags TagsFor(const UavImageSetOptions& o, const std::string& date_time) {
  ExifTags tags;
  tags.make = o.camera.make;
  tags.model = o.camera.model;
  tags.date_time = date_time;
  tags.focal_length_mm = o.camera.focal_length_mm;
  tags.focal_length_35mm = static_cast<int>(std::lround(o.camera.focal_length_35mm()));
  tags.focal_plane_px_per_cm = o.camera.width_px / (0.1 * o.camera.sensor_width_mm);
  tags.width = static_cast<uint32_t>(o.camera.width_px);
  tags.height = static_cast<uint32_t>(o.camera.height_px);
  return tags;
}

// The APP1 payloads of a photo: EXIF (with GPS unless switched off), and
// DJI's XMP with the relative altitude (above the ground, where it took
// off) and the gimbal angles.
Result<std::vector<std::vector<uint8_t>>> Metadata(const UavImageRecord& r, const UavImageSetOptions& o,
                                                   const Scene& scene) {
  ExifTags tags = TagsFor(o, r.date_time);
  if (o.write_gps) tags.gps = ExifGps{r.gps_position.latitude_deg, r.gps_position.longitude_deg, r.gps_position.height_m};
  auto exif = BuildExifApp1(tags);
  if (!exif.ok()) return exif.error();
  std::vector<std::vector<uint8_t>> segments;
  segments.push_back(std::move(exif).value());
  if (o.write_gps) {
    DjiXmp xmp;
    xmp.absolute_altitude_m = r.gps_position.height_m;
    xmp.relative_altitude_m = r.gps_local.z() - scene.ground_z();
    xmp.gimbal_yaw_deg = xmp.flight_yaw_deg = WrapDegrees(r.yaw_deg);
    xmp.gimbal_pitch_deg = r.pitch_deg;
    xmp.gimbal_roll_deg = r.roll_deg;
    segments.push_back(BuildDjiXmpApp1(xmp));
  }
  return segments;
}

Status MakeFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    return MakeError(ErrorCode::kIoError, folder.string() + ": cannot create the folder: " +
                                              (ec ? ec.message() : std::string("a file is in the way")));
  }
  return Status::Ok();
}

Status WriteTruth(const Scene& scene, const UavImageSet& set, const std::string& path) {
  SceneTruth truth = scene.Truth();
  AcquisitionTruth acquisition;
  acquisition.kind = "uav_images";
  for (const UavImageRecord& r : set.images) acquisition.positions.push_back(r.camera.pose.Centre() + scene.origin());
  acquisition.noise_sigma_m = set.gps_written ? set.gps.horizontal_sigma_m : 0.0;
  truth.acquisition = std::move(acquisition);
  return WriteTruthJson(truth, path);
}

}  // namespace

GeodeticPosition LocalToGeodetic(const GeodeticPosition& origin, const Vector3d& local) {
  const GeographicLib::LocalCartesian frame(origin.latitude_deg, origin.longitude_deg, origin.height_m);
  GeodeticPosition out;
  frame.Reverse(local.x(), local.y(), local.z(), out.latitude_deg, out.longitude_deg, out.height_m);
  return out;
}

Vector3d GeodeticToLocal(const GeodeticPosition& origin, const GeodeticPosition& p) {
  const GeographicLib::LocalCartesian frame(origin.latitude_deg, origin.longitude_deg, origin.height_m);
  Vector3d local;
  frame.Forward(p.latitude_deg, p.longitude_deg, p.height_m, local.x(), local.y(), local.z());
  return local;
}

Result<UavImageSet> RenderUavImageSet(const Scene& scene, const FlightPlan& plan, const UavImageSetOptions& o,
                                      const std::string& out_dir, uint64_t seed, const Progress& progress) {
  if (!scene.finalized()) return MakeError(ErrorCode::kFailedPrecondition, "uav image set: the scene is not finalised");
  if (plan.poses.empty()) return Bad("the flight plan has no photos");
  if (Status s = ValidateOptions(o); !s.ok()) return s.error();
  if (Status s = ValidateRenderOptions(o.render); !s.ok()) return s.error();
  auto intrinsics = IntrinsicsFor(o.camera);
  if (!intrinsics.ok()) return intrinsics.error();
  // Fails early on tags no photo could carry (non-ASCII make, bad time).
  if (auto probe = BuildExifApp1(TagsFor(o, o.start_time)); !probe.ok()) {
    return probe.error();
  }
  auto records = PlanRecords(scene, plan, o, *intrinsics);
  if (!records.ok()) return records.error();
  AddGps(*records, o, seed);

  const std::filesystem::path root(out_dir);
  if (Status s = MakeFolder(root / "images"); !s.ok()) return s.error();
  UavImageSet set;
  set.out_dir = out_dir;
  set.site_origin = o.site_origin;
  set.scene_origin = scene.origin();
  set.camera = o.camera;
  set.gps = o.gps;
  set.gps_written = o.write_gps;
  set.seed = seed;
  const size_t n = records->size();
  for (size_t i = 0; i < n; ++i) {
    UavImageRecord& r = (*records)[i];
    const Progress sub = progress.Sub(static_cast<double>(i) / n, static_cast<double>(i + 1) / n);
    // One texture seed for the whole set: every photo sees the same surfaces.
    auto image = RenderUavImage(scene, r.camera, o.render, seed, sub);
    if (!image.ok()) return image.error();
    auto metadata = Metadata(r, o, scene);
    if (!metadata.ok()) return metadata.error();
    JpegImage jpeg{image->width, image->height, image->rgb, o.jpeg_quality, std::move(metadata).value()};
    if (Status s = WriteJpegFile(jpeg, (root / r.file).string()); !s.ok()) return s.error();
    set.images.push_back(std::move(r));
  }
  if (Status s = WriteUavCamerasJson(set, (root / "cameras.json").string()); !s.ok()) return s.error();
  if (Status s = WriteTruth(scene, set, (root / "truth.json").string()); !s.ok()) return s.error();
  if (!progress.Update("render", 1.0)) return MakeError(ErrorCode::kCancelled, "uav image set: cancelled");
  return set;
}

}  // namespace asbuilt::synth
