#include "bench/bench_scene.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <numeric>

#include "core/synth/pipe_rack_scene.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt::bench {

namespace {

[[noreturn]] void Fail(const Error& e) {
  fmt::print(stderr, "bench: scene generation failed: {}\n", e.ToString());
  std::exit(1);
}

}  // namespace

std::string BenchSceneDescription(bool georeferenced) {
  return fmt::format("synth pipe rack (2 levels, 2 walls, 24 m) at {}, TLS from its default "
                     "stations, 2 mm range noise, scan order",
                     georeferenced ? "500000,4000000,100" : "the origin");
}

PointCloud MakeBenchCloud(size_t points, uint64_t seed, bool georeferenced) {
  synth::PipeRackOptions rack;
  if (georeferenced) rack.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  rack.length_m = 24.0;
  rack.levels = 2;
  rack.walls = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  if (!scene.ok()) Fail(scene.error());

  // Returns grow as 1/step^2: probe at a coarse step, then aim 5 % over.
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.4;
  auto probe = synth::ScanTls(*scene, tls, seed);
  if (!probe.ok()) Fail(probe.error());
  const double ratio = static_cast<double>(points) * 1.05 / static_cast<double>(probe->cloud.size());
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.4 / std::sqrt(std::max(ratio, 1e-6));
  auto scan = synth::ScanTls(*scene, tls, seed);
  if (!scan.ok()) Fail(scan.error());
  PointCloud cloud = std::move(scan->cloud);
  // Keep xyz + intensity: what a plain scanner export carries.
  cloud.labels().clear();
  cloud.object_ids().clear();
  cloud.normals().clear();
  cloud.colors().clear();
  cloud.extra_fields().clear();
  if (cloud.size() > points) {
    std::vector<uint32_t> first(points);
    std::iota(first.begin(), first.end(), 0u);
    cloud = cloud.Gather(first);
  }
  return cloud;
}

}  // namespace asbuilt::bench
