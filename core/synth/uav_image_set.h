// A synthetic UAV photo set on disk: one JPEG per pose of a flight plan,
// with EXIF (camera, focal length, time, GPS) and DJI-style XMP (relative
// altitude, gimbal angles), plus the truth to test a reconstruction with.
//
//   out_dir/images/IMG_0001.jpg ...  the photos, in plan order
//   out_dir/cameras.json             intrinsics, poses, true and written GPS (uav_cameras_json.h)
//   out_dir/truth.json               the scene's truth (truth_json.h), acquisition kind "uav_images"
//
// Frames. The scene's local frame is the ENU frame of the site: x east,
// y north, z up, metres, with the geodetic site origin (`site_origin`,
// WGS 84 latitude, longitude, ellipsoidal height) at local (0, 0, 0) —
// GeographicLib::LocalCartesian(site_origin) maps local <-> geodetic. The
// EXIF GPS of a photo is its true camera centre through that mapping plus
// Gaussian noise (horizontal: east and north independently; vertical).
// Heights are ellipsoidal both ways (no geoid), written as GPSAltitude.
// truth.json is in the scene's global frame, local + Scene::origin(): build
// the scene with origin (0, 0, 0) (as the CLI does) and truth.json,
// cameras.json and ENU around site_origin are all the same frame.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/synth/flight_plan.h"
#include "core/synth/uav_camera.h"
#include "core/synth/uav_image_renderer.h"

namespace asbuilt::synth {

class Scene;

struct GeodeticPosition {
  double latitude_deg = 0.0;   // WGS 84, north positive
  double longitude_deg = 0.0;  // east positive
  double height_m = 0.0;       // ellipsoidal
};

struct GpsNoiseOptions {
  double horizontal_sigma_m = 0.02;  // per axis (east, north), >= 0
  double vertical_sigma_m = 0.03;    // >= 0

  static GpsNoiseOptions Rtk() { return {0.02, 0.03}; }
  static GpsNoiseOptions Plain() { return {2.0, 4.0}; }
  static GpsNoiseOptions Exact() { return {0.0, 0.0}; }
};

struct UavImageSetOptions {
  UavCameraOptions camera;
  UavRenderOptions render;
  GpsNoiseOptions gps;
  bool write_gps = true;  // false: photos without GPS tags (a set "with no GPS")
  // Default: Shanghai, where the paper's bent cap was flown.
  GeodeticPosition site_origin{31.2304, 121.4737, 12.0};
  int jpeg_quality = 92;  // [1, 100]
  std::string start_time = "2026:12:12 10:00:00";  // EXIF DateTime of the first photo
  int seconds_per_photo = 3;                       // added per photo, >= 0
  std::string file_prefix = "IMG_";                // images/IMG_0001.jpg
};

struct UavImageRecord {
  std::string file;  // relative to out_dir, "images/IMG_0001.jpg"
  std::string leg;   // of the flight plan
  PinholeCamera camera;  // true intrinsics and pose (local frame)
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  GeodeticPosition true_position;  // of the camera centre
  GeodeticPosition gps_position;   // written to the EXIF (noisy)
  Eigen::Vector3d gps_local = Eigen::Vector3d::Zero();  // gps_position in the local frame
  std::string date_time;  // EXIF "YYYY:MM:DD HH:MM:SS"
};

struct UavImageSet {
  std::string out_dir;
  GeodeticPosition site_origin;  // geodetic position of local (0, 0, 0)
  Eigen::Vector3d scene_origin = Eigen::Vector3d::Zero();  // Scene::origin() (truth.json = local + this)
  UavCameraOptions camera;
  GpsNoiseOptions gps;
  bool gps_written = true;
  uint64_t seed = 0;
  std::vector<UavImageRecord> images;
};

// Renders and writes the set. out_dir is created when missing; files in it
// are replaced (photos of an earlier, larger set stay: use a fresh folder).
// The photos are rendered one after the other, each in parallel rows
// (options.render.threads). Errors: kInvalidArgument (named option; an empty plan; a
// site origin off the globe; a photo taken inside an object or under the
// ground, naming the photo and the object), kFailedPrecondition (scene not
// finalised), kIoError naming the path that cannot be written, kCancelled.
// Deterministic: the same inputs and seed give the same bytes.
Result<UavImageSet> RenderUavImageSet(const Scene& scene, const FlightPlan& plan,
                                      const UavImageSetOptions& options, const std::string& out_dir,
                                      uint64_t seed, const Progress& progress = {});

// Local (ENU around `origin`) <-> geodetic, through GeographicLib.
GeodeticPosition LocalToGeodetic(const GeodeticPosition& origin, const Eigen::Vector3d& local);
Eigen::Vector3d GeodeticToLocal(const GeodeticPosition& origin, const GeodeticPosition& position);

}  // namespace asbuilt::synth
