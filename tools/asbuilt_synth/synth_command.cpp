#include "tools/asbuilt_synth/synth_command.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/io/cloud_io.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/station_layout.h"
#include "core/synth/tls_scanner.h"
#include "core/synth/truth_json.h"
#include "core/synth/uav_sampler.h"

namespace asbuilt::tools {

namespace {

using namespace asbuilt::synth;

Result<Eigen::Vector3d> ParseOrigin(const std::string& text) {
  Eigen::Vector3d v;
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  if (!(in >> v.x() >> comma1 >> v.y() >> comma2 >> v.z()) || comma1 != ',' || comma2 != ',' || !in.eof()) {
    return MakeError(ErrorCode::kInvalidArgument, "--origin: expected x,y,z (got '" + text + "')");
  }
  if (!v.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "--origin: not finite");
  return v;
}

Result<Scene> BuildScene(const SynthArgs& a, const Eigen::Vector3d& origin) {
  if (a.scene == "pipe-rack") {
    PipeRackOptions o;
    o.origin = origin;
    o.pipes = a.pipes;
    o.levels = a.levels;
    o.walls = a.walls;
    o.length_m = a.length_m;
    o.standard = a.standard;
    return BuildPipeRack(o, a.seed);
  }
  if (a.scene == "precast" || a.scene == "precast-yard") {
    PrecastYardOptions o;
    o.origin = origin;
    o.beams = a.beams;
    o.bent_caps = a.bent_caps;
    return BuildPrecastYard(o, a.seed);
  }
  return MakeError(ErrorCode::kInvalidArgument, "--scene: '" + a.scene + "' is not pipe-rack or precast");
}

Result<ScanResult> Acquire(const SynthArgs& a, const Scene& scene) {
  if (a.scanner == "tls") {
    TlsOptions o;
    o.stations = a.stations > 0 ? SuggestStations(scene, a.stations) : scene.default_stations();
    if (a.stations < 0) o.stations.clear();  // the scanner names the problem
    o.horizontal_step_deg = o.vertical_step_deg = a.step_deg;
    o.range_noise_sigma_m = a.range_noise_mm * 1e-3;
    if (a.outliers >= 0) o.outlier_fraction = a.outliers;
    o.normals = a.normals;
    o.part_ids = a.part_ids;
    o.colors = a.colors;
    o.station_ids = true;
    o.threads = a.threads;
    return ScanTls(scene, o, a.seed);
  }
  if (a.scanner == "uav") {
    UavOptions o;
    o.density_per_m2 = a.density;
    o.noise_sigma_m = a.noise_mm * 1e-3;
    if (a.outliers >= 0) o.outlier_fraction = a.outliers;
    o.normals = a.normals;
    o.part_ids = a.part_ids;
    o.threads = a.threads;
    return SampleUav(scene, o, a.seed);
  }
  return MakeError(ErrorCode::kInvalidArgument, "--scanner: '" + a.scanner + "' is not tls or uav");
}

void PrintSummary(const SynthArgs& a, const Scene& scene, const ScanResult& scan, const SceneTruth& truth) {
  std::map<std::string, std::pair<int, uint64_t>> by_type;
  for (const auto& o : truth.objects) {
    auto& entry = by_type[std::string(ObjectTypeName(o.type))];
    ++entry.first;
    entry.second += o.point_count;
  }
  const Bounds3d b = scan.cloud.GlobalBounds();
  std::printf("scene %s, seed %llu, origin %.3f,%.3f,%.3f, %zu objects (%zu primitives)\n", scene.name().c_str(),
              static_cast<unsigned long long>(a.seed), scene.origin().x(), scene.origin().y(), scene.origin().z(),
              truth.objects.size(), scene.primitive_count());
  for (const auto& [type, entry] : by_type) {
    std::printf("  %-13s %4d objects %10llu points\n", type.c_str(), entry.first,
                static_cast<unsigned long long>(entry.second));
  }
  const ScanStats& s = scan.stats;
  std::printf("%s: %zu %s, %llu points (%llu outliers, %llu mixed pixels) from %llu %s in %.2f s (%.2f M/s)\n",
              a.scanner.c_str(), scan.acquisition.positions.size(), a.scanner == "tls" ? "stations" : "cameras",
              static_cast<unsigned long long>(s.points), static_cast<unsigned long long>(s.outliers),
              static_cast<unsigned long long>(s.mixed_pixels), static_cast<unsigned long long>(s.rays),
              a.scanner == "tls" ? "rays" : "samples", s.seconds, s.seconds > 0 ? s.rays / s.seconds * 1e-6 : 0.0);
  if (!b.empty()) {
    std::printf("bounds %.3f,%.3f,%.3f .. %.3f,%.3f,%.3f\n", b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(),
                b.max.z());
  }
  std::printf("wrote %s%s%s\n", a.out.c_str(), a.truth.empty() ? "" : " and ", a.truth.c_str());
}

}  // namespace

Status RunSynth(const SynthArgs& a) {
  if (a.out.empty()) return MakeError(ErrorCode::kInvalidArgument, "--out: a cloud path is required");
  auto origin = ParseOrigin(a.origin);
  if (!origin.ok()) return origin.error();
  auto scene = BuildScene(a, *origin);
  if (!scene.ok()) return scene.error();
  auto scan = Acquire(a, *scene);
  if (!scan.ok()) return scan.error();
  if (Status s = io::WritePointCloud(a.out, scan->cloud); !s.ok()) return s;
  const SceneTruth truth = TruthFor(*scene, *scan);
  if (!a.truth.empty()) {
    if (Status s = WriteTruthJson(truth, a.truth); !s.ok()) return s;
  }
  PrintSummary(a, *scene, *scan, truth);
  return Status::Ok();
}

}  // namespace asbuilt::tools
