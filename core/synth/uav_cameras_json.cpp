#include "core/synth/uav_cameras_json.h"

#include <Eigen/Geometry>
#include <filesystem>

#include "core/io/base/file_writer.h"
#include "core/synth/json_node.h"

namespace asbuilt::synth {

namespace {

using json::Json;
using json::Node;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr const char* kFrameNote =
    "local = ENU metres around site_origin (x east, y north, z up); x_cam = R x_local + t, camera looks along +z, "
    "x right, y down; pixel (col,row) centre at (col+0.5,row+0.5); truth.json = local + scene_origin";

Json V3(const Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json M3(const Matrix3d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

Json Geodetic(const GeodeticPosition& g) {
  return {{"latitude_deg", g.latitude_deg}, {"longitude_deg", g.longitude_deg}, {"height_m", g.height_m}};
}

Json CameraJson(const UavCameraOptions& c, const CameraIntrinsics& k) {
  return {{"make", c.make},
          {"model", c.model},
          {"width", k.width},
          {"height", k.height},
          {"focal_length_mm", c.focal_length_mm},
          {"sensor_width_mm", c.sensor_width_mm},
          {"sensor_height_mm", c.sensor_height_mm()},
          {"focal_length_35mm", c.focal_length_35mm()},
          {"colmap_model", k.has_distortion() ? "RADIAL" : "PINHOLE"},
          {"fx", k.fx},
          {"fy", k.fy},
          {"cx", k.cx},
          {"cy", k.cy},
          {"k1", k.k1},
          {"k2", k.k2},
          {"K", M3(k.K())}};
}

Json ImageJson(const UavImageRecord& r) {
  const Eigen::Quaterniond q(r.camera.pose.R);
  return {{"file", r.file},
          {"name", std::filesystem::path(r.file).filename().string()},
          {"leg", r.leg},
          {"R", M3(r.camera.pose.R)},
          {"t", V3(r.camera.pose.t)},
          {"qvec", Json::array({q.w(), q.x(), q.y(), q.z()})},
          {"centre", V3(r.camera.pose.Centre())},
          {"yaw_deg", r.yaw_deg},
          {"pitch_deg", r.pitch_deg},
          {"roll_deg", r.roll_deg},
          {"true_gps", Geodetic(r.true_position)},
          {"gps", Geodetic(r.gps_position)},
          {"gps_local", V3(r.gps_local)},
          {"date_time", r.date_time}};
}

// ---- reading -------------------------------------------------------------

Matrix3d ReadM3(const Node& n) {
  if (n.Size() != 3) n.Fail("expected 3 rows of 3 numbers");
  Matrix3d m;
  for (size_t r = 0; r < 3; ++r) m.row(static_cast<int>(r)) = n.At(r).Vec3().transpose();
  return m;
}

GeodeticPosition ReadGeodetic(const Node& n) {
  return {n["latitude_deg"].Number(), n["longitude_deg"].Number(), n["height_m"].Number()};
}

int ReadInt(const Node& n) {
  const int64_t v = n.Integer();
  if (v < 0 || v > 1'000'000'000) n.Fail("out of range");
  return static_cast<int>(v);
}

UavImageSet ReadSet(const Node& root) {
  if (root["schema"].String() != kUavCamerasSchema) root["schema"].Fail("not an " + std::string(kUavCamerasSchema) + " file");
  const int64_t version = root["version"].Integer();
  if (version < 1 || version > kUavCamerasVersion) {
    root["version"].Fail("version " + std::to_string(version) + " is not supported");
  }
  UavImageSet set;
  set.seed = static_cast<uint64_t>(root["seed"].Integer());
  set.site_origin = ReadGeodetic(root["site_origin"]);
  set.scene_origin = root["scene_origin"].Vec3();
  set.gps = {root["gps_noise"]["horizontal_sigma_m"].Number(), root["gps_noise"]["vertical_sigma_m"].Number()};
  set.gps_written = root["gps_written"].Bool();
  const Node c = root["camera"];
  set.camera.make = c["make"].String();
  set.camera.model = c["model"].String();
  set.camera.width_px = ReadInt(c["width"]);
  set.camera.height_px = ReadInt(c["height"]);
  set.camera.focal_length_mm = c["focal_length_mm"].Number();
  set.camera.sensor_width_mm = c["sensor_width_mm"].Number();
  set.camera.k1 = c["k1"].Number();
  set.camera.k2 = c["k2"].Number();
  CameraIntrinsics k{set.camera.width_px, set.camera.height_px, c["fx"].Number(), c["fy"].Number(),
                     c["cx"].Number(),    c["cy"].Number(),     set.camera.k1,     set.camera.k2};
  const Node images = root["images"];
  for (size_t i = 0; i < images.Size(); ++i) {
    const Node n = images.At(i);
    UavImageRecord r;
    r.file = n["file"].String();
    r.leg = n["leg"].String();
    r.camera.intrinsics = k;
    r.camera.pose.R = ReadM3(n["R"]);
    r.camera.pose.t = n["t"].Vec3();
    r.yaw_deg = n["yaw_deg"].Number();
    r.pitch_deg = n["pitch_deg"].Number();
    r.roll_deg = n["roll_deg"].Number();
    r.true_position = ReadGeodetic(n["true_gps"]);
    r.gps_position = ReadGeodetic(n["gps"]);
    r.gps_local = n["gps_local"].Vec3();
    r.date_time = n["date_time"].String();
    set.images.push_back(std::move(r));
  }
  return set;
}

}  // namespace

std::string UavCamerasToJson(const UavImageSet& set) {
  const CameraIntrinsics k = set.images.empty() ? CameraIntrinsics{} : set.images.front().camera.intrinsics;
  Json images = Json::array();
  for (const UavImageRecord& r : set.images) images.push_back(ImageJson(r));
  const Json j = {{"schema", kUavCamerasSchema},
                  {"version", kUavCamerasVersion},
                  {"seed", set.seed},
                  {"frame", kFrameNote},
                  {"site_origin", Geodetic(set.site_origin)},
                  {"scene_origin", V3(set.scene_origin)},
                  {"gps_noise", {{"horizontal_sigma_m", set.gps.horizontal_sigma_m},
                                 {"vertical_sigma_m", set.gps.vertical_sigma_m}}},
                  {"gps_written", set.gps_written},
                  {"camera", CameraJson(set.camera, k)},
                  {"images", std::move(images)}};
  return j.dump(1) + "\n";
}

Status WriteUavCamerasJson(const UavImageSet& set, const std::string& path) {
  auto writer = io::FileWriter::Create(path);
  if (!writer.ok()) return writer.error();
  (*writer)->Write(UavCamerasToJson(set));
  return (*writer)->Commit();
}

Result<UavImageSet> ParseUavCamerasJson(std::string_view text, std::string_view source_name) {
  return json::ParseJsonDocument<UavImageSet>(text, source_name, [](const Node& root) { return ReadSet(root); });
}

Result<UavImageSet> ReadUavCamerasJson(const std::string& path) {
  auto text = json::ReadTextFile(path);
  if (!text.ok()) return text.error();
  auto set = ParseUavCamerasJson(*text, path);
  if (set.ok()) set->out_dir = std::filesystem::path(path).parent_path().string();
  return set;
}

}  // namespace asbuilt::synth
