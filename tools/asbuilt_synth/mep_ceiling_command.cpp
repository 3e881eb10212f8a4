#include "tools/asbuilt_synth/mep_ceiling_command.h"
#include "tools/asbuilt_synth/command_exit.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "core/io/base/file_writer.h"
#include "core/io/cloud_io.h"
#include "core/synth/mep_ceiling_scene.h"
#include "core/synth/mep_truth_json.h"

namespace asbuilt::tools {

namespace {

using namespace asbuilt::synth;

struct MepCeilingArgs {
  std::string out;
  uint64_t seed = 1;
  int64_t points = 2'000'000;
  int components = 120;
  int stations = 6;
  double width_m = 24.0, depth_m = 16.0;
  double noise_mm = 2.0;
};

// The core names its options by field; the user typed flags.
Error WithFlag(Error e) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"target_points", "--points"}, {"components", "--components"}, {"stations", "--stations"},
      {"width_m", "--width"},        {"depth_m", "--depth"},         {"noise_m", "--noise-mm"}};
  if (e.code != ErrorCode::kInvalidArgument) return e;
  for (const auto& [field, flag] : kFlags) {
    if (e.message.find(field) != std::string::npos) {
      std::string message = flag;
      message += ": ";
      message += e.message;
      e.message = message;
      break;
    }
  }
  return e;
}

Status WriteText(const std::string& path, const std::string& text) {
  auto writer = io::FileWriter::Create(path);
  if (!writer.ok()) return writer.error();
  (*writer)->Write(text);
  return (*writer)->Commit();
}

void PrintSummary(const MepCeilingScene& s, double build_s, double write_s) {
  std::map<std::string_view, int> statuses;
  for (const auto& t : s.truth) ++statuses[MepStatusName(t.status)];
  std::printf("design: %zu components, %zu connections, %zu structural elements\n", s.design.components.size(),
              s.design.connections.size(), s.design.structure.size());
  std::printf("as built:");
  for (const auto& [name, n] : statuses) std::printf(" %s %d", std::string(name).c_str(), n);
  std::printf("\n");
  std::map<bim::ScanClass, size_t> classes;
  for (bim::ScanClass c : s.point_class) ++classes[c];
  std::printf("scan: %zu points from %zu stations (step %.3f deg):", s.scan.size(), s.stations.size(), s.scan_step_deg);
  for (bim::ScanClass c : bim::kAllScanClasses) std::printf(" %s %zu", std::string(bim::ScanClassName(c)).c_str(), classes[c]);
  std::printf("\n");
  std::printf("generated in %.2f s, written in %.2f s\n", build_s, write_s);
}

Status Run(const MepCeilingArgs& a) {
  MepCeilingOptions o;
  o.target_points = a.points;
  o.components = a.components;
  o.stations = a.stations;
  o.width_m = a.width_m;
  o.depth_m = a.depth_m;
  o.noise_m = a.noise_mm * 1e-3;
  const auto t0 = std::chrono::steady_clock::now();
  auto scene = BuildMepCeilingScene(o, a.seed);
  if (!scene.ok()) return WithFlag(scene.error());
  const auto t1 = std::chrono::steady_clock::now();
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec || !std::filesystem::is_directory(a.out)) {
    return MakeError(ErrorCode::kIoError, "--out: cannot create the folder " + a.out);
  }
  const std::filesystem::path dir(a.out);
  if (Status s = WriteText((dir / "design.ifc").string(), scene->design_ifc); !s.ok()) return s;
  if (Status s = io::WritePointCloud((dir / "scan.ply").string(), scene->scan); !s.ok()) return s;
  if (Status s = WriteMepTruthJson(*scene, a.seed, o.origin, (dir / "truth.json").string()); !s.ok()) return s;
  const auto t2 = std::chrono::steady_clock::now();
  PrintSummary(*scene, std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  std::printf("wrote %s/design.ifc, %s/scan.ply, %s/truth.json\n", a.out.c_str(), a.out.c_str(), a.out.c_str());
  return Status::Ok();
}

}  // namespace

int MepCeilingMain(int argc, char** argv) {
  CLI::App app{"asbuilt-synth mep-ceiling: a floor's MEP ceiling (design IFC, as-built deviations, TLS scan, truth)"};
  MepCeilingArgs a;
  app.add_option("--out", a.out, "output folder (design.ifc, scan.ply, truth.json)")->required();
  app.add_option("--seed", a.seed, "layout, deviation and scan seed")->capture_default_str();
  app.add_option("--points", a.points, "scan points, about")->capture_default_str();
  app.add_option("--components", a.components, "MEP components to design, about")->capture_default_str();
  app.add_option("--stations", a.stations, "scanner stations")->capture_default_str();
  app.add_option("--width", a.width_m, "floor extent along x, m")->capture_default_str();
  app.add_option("--depth", a.depth_m, "floor extent along y, m")->capture_default_str();
  app.add_option("--noise-mm", a.noise_mm, "range noise sigma")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return CommandExitCode(Run(a));
}

}  // namespace asbuilt::tools
