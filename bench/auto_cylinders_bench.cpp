// Automatic mode (issue 4, step 8): AsBuilt's DetectCylinders beside
// CloudCompare's RANSAC shape detection (qRANSAC_SD, `-RANSAC` on its
// command line, run headless as a subprocess) on the same scanned rack, in
// one run, against the generator's truth.
//
//   asbuilt-bench-auto-cylinders [--points 1000000] [--seed 7] [--runs 3]
//       [--out DIR] [--cloudcompare CloudCompare] [--threads 0]
//
// The cloud: a pipe rack from the scene generator (18 m, two levels, two
// walls, columns, clutter, elbows, a tee, a reducer, a flange), scanned by
// the TLS simulator from its default stations over the half space towards
// the rack (2 mm range noise, 10 % outliers), cut to --points in scan order,
// prepared as the fit_pipes job prepares it (PrepareSurfaces: normals,
// curvature, measured spacing and noise). Both programs get the same points
// with the same normals (DIR/cloud.ply, x y z nx ny nz) and the same
// thresholds: distance, normal deviation, bitmap cell, minimum support and
// probability; both detect planes and cylinders. DIR/truth.json is the
// scene's truth. A truth pipe is found when exactly one detected cylinder
// lies on it (axes within 2 deg, mid point within half a radius of the truth
// axis, extents overlapping); several are duplicates; a cylinder on no truth
// pipe (or tee) is spurious. CloudCompare's cylinders are read from the
// primitives it saves (DIR/cc_run<k>/, PLY meshes: two rings of vertices
// at the cylinder's radius). Its time is the RANSAC alone (from its log
// lines, timestamped as they arrive), not loading or saving.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "core/common/parallel_for.h"
#include "core/fitting/cylinder_detection.h"
#include "core/io/cloud_io.h"
#include "core/segmentation/surface_preparation.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/scan_result.h"
#include "core/synth/tls_scanner.h"
#include "core/synth/truth_json.h"

namespace asbuilt::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

[[noreturn]] void Fail(const std::string& what) {
  fmt::print(stderr, "bench: {}\n", what);
  std::exit(1);
}

// --- The scene ---------------------------------------------------------------

struct Rack {
  PointCloud cloud;
  synth::SceneTruth truth;
  CloudScale scale;
  double prepare_seconds = 0.0;
};

Rack MakeRack(size_t points, uint64_t seed) {
  synth::PipeRackOptions options;
  options.length_m = 18.0;
  options.pipes = 7;
  options.levels = 2;
  options.walls = 2;
  auto scene = synth::BuildPipeRack(options, seed);
  if (!scene.ok()) Fail(scene.error().ToString());
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.range_noise_sigma_m = 0.002;
  tls.outlier_fraction = 0.10;
  // The half space towards the rack (as the fitting tests scan it).
  tls.horizontal_min_deg = 0.0;
  tls.horizontal_max_deg = 180.0;
  tls.vertical_min_deg = -15.0;
  tls.vertical_max_deg = 60.0;
  // Returns grow as 1/step^2: probe coarse, then aim 3 % over and cut.
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.4;
  auto probe = synth::ScanTls(*scene, tls, seed);
  if (!probe.ok()) Fail(probe.error().ToString());
  const double ratio = 1.03 * static_cast<double>(points) / static_cast<double>(probe->cloud.size());
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.4 / std::sqrt(std::max(ratio, 1e-6));
  auto scan = synth::ScanTls(*scene, tls, seed);
  if (!scan.ok()) Fail(scan.error().ToString());
  Rack rack;
  rack.truth = synth::TruthFor(*scene, *scan);
  rack.cloud = std::move(scan->cloud);
  if (rack.cloud.size() > points) {
    std::vector<uint32_t> first(points);
    std::iota(first.begin(), first.end(), 0u);
    rack.cloud = rack.cloud.Gather(first);
  }
  const auto start = Clock::now();
  auto prepared = PrepareSurfaces(rack.cloud);
  rack.prepare_seconds = Seconds(start);
  if (!prepared.ok()) Fail(prepared.error().ToString());
  rack.scale = prepared->scale;
  return rack;
}

// --- Truth matching ------------------------------------------------------------

struct Found {
  Cylinder cylinder;
  double start_t = 0.0, end_t = 0.0;
};

struct TruthPipe {
  std::string name;
  Cylinder axis;  // local, point = start centre
  double length = 0.0;
  bool counted = false;  // a straight pipe the scan sees well (else a tee's run/branch, or barely seen)
};

std::vector<TruthPipe> TruthPipes(const Rack& rack, size_t min_points) {
  std::map<int32_t, size_t> points_of;
  for (int32_t id : rack.cloud.object_ids()) ++points_of[id];
  std::vector<TruthPipe> out;
  for (const auto& o : rack.truth.objects) {
    auto add = [&](const synth::CylinderTruth& c, bool counted) {
      out.push_back({o.name, Cylinder{c.axis_point - rack.cloud.origin(), c.direction, c.radius}, c.length, counted});
    };
    if (o.type == synth::ObjectType::kPipe && o.cylinder) add(*o.cylinder, points_of[o.id] >= min_points);
    if (o.type == synth::ObjectType::kTee && o.tee) {
      add(o.tee->run, false);
      add(o.tee->branch, false);
    }
  }
  return out;
}

bool Matches(const Found& d, const TruthPipe& p) {
  if (AxisAngleDeg(d.cylinder.direction, p.axis.direction) > 2.0) return false;
  const Eigen::Vector3d mid = AxisPoint(d.cylinder, 0.5 * (d.start_t + d.end_t));
  if (DistanceToAxis(p.axis, mid) > 0.5 * p.axis.radius) return false;
  const double a = AxisParameter(p.axis, AxisPoint(d.cylinder, d.start_t));
  const double b = AxisParameter(p.axis, AxisPoint(d.cylinder, d.end_t));
  return std::max(a, b) > 0.0 && std::min(a, b) < p.length;
}

struct Score {
  size_t cylinders = 0;
  int pipes = 0, found = 0, missed = 0, duplicated = 0, spurious = 0;
  std::vector<double> radius_mm, axis_deg;
  std::vector<std::string> per_pipe;  // "L-01 pipe 1 (r 57.1 mm): 1 cylinder, +0.21 mm"
};

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

Score Evaluate(const std::vector<TruthPipe>& truth, const std::vector<Found>& found) {
  Score s;
  s.cylinders = found.size();
  for (const auto& d : found) {
    bool any = false;
    for (const auto& p : truth) any = any || Matches(d, p);
    if (!any) ++s.spurious;
  }
  for (const auto& p : truth) {
    if (!p.counted) continue;
    ++s.pipes;
    std::vector<const Found*> hits;
    for (const auto& d : found) {
      if (Matches(d, p)) hits.push_back(&d);
    }
    if (hits.empty()) {
      ++s.missed;
      s.per_pipe.push_back(fmt::format("{} (r {:.1f} mm): missed", p.name, p.axis.radius * 1e3));
      continue;
    }
    if (hits.size() > 1) ++s.duplicated;
    if (hits.size() == 1) ++s.found;
    // The radius error of a duplicated pipe: its worst piece (what a user would see).
    double worst = 0.0, worst_axis = 0.0;
    for (const Found* d : hits) {
      worst = std::max(worst, std::abs(d->cylinder.radius - p.axis.radius) * 1e3);
      worst_axis = std::max(worst_axis, AxisAngleDeg(d->cylinder.direction, p.axis.direction));
    }
    s.radius_mm.push_back(worst);
    s.axis_deg.push_back(worst_axis);
    s.per_pipe.push_back(fmt::format("{} (r {:.1f} mm): {} cylinder(s), worst radius error {:.2f} mm", p.name,
                                     p.axis.radius * 1e3, hits.size(), worst));
  }
  return s;
}

// --- AsBuilt -------------------------------------------------------------------

struct Run {
  std::vector<Found> found;
  double seconds = 0.0;
  bool ok = false;
  std::string failure;
};

Run RunAsBuilt(const Rack& rack, const KdTree& tree, const CylinderDetectionOptions& options,
               CylinderDetectionReport& report) {
  Run run;
  const auto start = Clock::now();
  auto r = DetectCylinders(rack.cloud, tree, rack.scale, {}, options, {}, &report);
  run.seconds = Seconds(start);
  if (!r.ok()) {
    run.failure = r.error().ToString();
    return run;
  }
  run.ok = true;
  for (const auto& d : *r) run.found.push_back({d.cylinder, d.start_t, d.end_t});
  return run;
}

// --- CloudCompare --------------------------------------------------------------

// Positions and normals only: what CloudCompare needs, and quick to load.
void WriteCloudForCloudCompare(const Rack& rack, const std::string& path) {
  PointCloud copy;
  copy.SetOrigin(rack.cloud.origin());
  copy.positions() = rack.cloud.positions();
  copy.normals() = rack.cloud.normals();
  for (auto& n : copy.normals()) {
    if (!n.allFinite()) n = Eigen::Vector3f::UnitZ();  // CloudCompare wants one everywhere
  }
  if (Status s = io::WritePointCloud(path, copy); !s.ok()) Fail(s.error().ToString());
}

// The vertices of a binary little-endian PLY mesh with float x y z first.
std::vector<Eigen::Vector3d> PlyVertices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t vertices = 0, stride = 0;
  bool in_vertex = false;
  while (std::getline(in, line)) {
    if (line.rfind("element vertex ", 0) == 0) {
      vertices = std::stoul(line.substr(15));
      in_vertex = true;
    } else if (line.rfind("element ", 0) == 0) {
      in_vertex = false;
    } else if (in_vertex && line.rfind("property ", 0) == 0) {
      const std::string type = line.substr(9, line.find(' ', 9) - 9);
      stride += type == "float" || type == "int" || type == "uint" ? 4 : type == "double" ? 8 : type == "uchar" ? 1 : 2;
    } else if (line == "end_header") {
      break;
    }
  }
  std::vector<Eigen::Vector3d> out;
  std::vector<char> buf(stride);
  for (size_t k = 0; k < vertices && in.read(buf.data(), static_cast<std::streamsize>(stride)); ++k) {
    float xyz[3];
    std::memcpy(xyz, buf.data(), sizeof xyz);
    out.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return out;
}

// A cylinder primitive's mesh is two rings of vertices (and maybe the cap
// centres): the axis is the principal direction along which the ring
// vertices all lie at one distance from the centroid's line.
std::optional<Found> CylinderFromMesh(const std::vector<Eigen::Vector3d>& v) {
  if (v.size() < 8) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : v) mean += p;
  mean /= static_cast<double>(v.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : v) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  std::optional<Found> best;
  double best_spread = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const Cylinder axis{mean, eig.eigenvectors().col(k).normalized(), 0.0};
    std::vector<double> r, t;
    double rmax = 0.0;
    for (const auto& p : v) rmax = std::max(rmax, DistanceToAxis(axis, p));
    for (const auto& p : v) {
      if (DistanceToAxis(axis, p) > 0.5 * rmax) r.push_back(DistanceToAxis(axis, p));
      t.push_back(AxisParameter(axis, p));
    }
    const double mean_r = std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size());
    double spread = 0.0;
    for (double x : r) spread = std::max(spread, std::abs(x - mean_r));
    if (spread < best_spread) {
      best_spread = spread;
      Found f;
      f.cylinder = Cylinder{mean, axis.direction, mean_r};
      f.start_t = *std::min_element(t.begin(), t.end());
      f.end_t = *std::max_element(t.begin(), t.end());
      best = f;
    }
  }
  return best;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

struct CloudCompareSettings {
  std::string executable;
  bool defaults = false;  // its own normals and default thresholds (from the cloud's extent), not ours
  double normal_radius = 0.0;
  double epsilon = 0.0, bitmap_epsilon = 0.0, normal_deg = 0.0, probability = 0.01;
  uint32_t support = 0;
};

// One run into `dir`: the RANSAC time is taken between the log line that
// echoes its last parameter and the first line after the detection.
Run RunCloudCompare(const CloudCompareSettings& cc, const std::string& cloud_path, const std::string& dir) {
  Run run;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string thresholds =
      cc.defaults ? std::string()
                  : fmt::format("EPSILON_ABSOLUTE {} BITMAP_EPSILON_ABSOLUTE {} MAX_NORMAL_DEV {} SUPPORT_POINTS {} "
                                "PROBABILITY {} ",
                                cc.epsilon, cc.bitmap_epsilon, cc.normal_deg, cc.support, cc.probability);
  // Out of the box, CloudCompare computes its own normals (octree, a radius of 4 spacings).
  const std::string normals = cc.defaults ? fmt::format("-OCTREE_NORMALS {} ", cc.normal_radius) : std::string();
  const std::string command = fmt::format(
      "cd {} && QT_QPA_PLATFORM=offscreen stdbuf -oL -eL {} -SILENT -AUTO_SAVE OFF -NO_TIMESTAMP -M_EXPORT_FMT PLY "
      "-O {} {}-RANSAC ENABLE_PRIMITIVE PLANE ENABLE_PRIMITIVE CYLINDER {}OUTPUT_INDIVIDUAL_PRIMITIVES OUT_MESH_DIR {} "
      "2>&1",
      Quote(dir), cc.executable, Quote(cloud_path), normals, thresholds, Quote(dir));
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    run.failure = "could not start: " + command;
    return run;
  }
  char buf[4096];
  std::optional<Clock::time_point> params_done, detection_done;
  std::string log;
  while (std::fgets(buf, sizeof buf, pipe)) {
    const auto now = Clock::now();
    const std::string line = buf;
    log += line;
    if (line.find("OUT_MESH_DIR : ") != std::string::npos) params_done = now;
    if (params_done && !detection_done && line.find(" : ") == std::string::npos &&
        (line.find("[qRansacSD]") != std::string::npos || line.find("[SAVING]") != std::string::npos)) {
      detection_done = now;
    }
  }
  const int status = pclose(pipe);
  if (status != 0 || !params_done || !detection_done) {
    run.failure = fmt::format("exit status {}; log tail:\n{}", status, log.substr(log.size() > 2000 ? log.size() - 2000 : 0));
    return run;
  }
  run.seconds = std::chrono::duration<double>(*detection_done - *params_done).count();
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find("_CYLINDER_") == std::string::npos || entry.path().extension() != ".ply") continue;
    if (auto f = CylinderFromMesh(PlyVertices(entry.path().string()))) {
      run.found.push_back(*f);
    }
  }
  std::sort(run.found.begin(), run.found.end(), [](const Found& a, const Found& b) {
    return std::lexicographical_compare(a.cylinder.point.data(), a.cylinder.point.data() + 3, b.cylinder.point.data(),
                                        b.cylinder.point.data() + 3);
  });
  run.ok = true;
  return run;
}

// --- Output --------------------------------------------------------------------

bool SameCylinders(const std::vector<Found>& a, const std::vector<Found>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].cylinder.point != b[k].cylinder.point || a[k].cylinder.radius != b[k].cylinder.radius) return false;
  }
  return true;
}

void PrintRow(const std::string& who, int run, const Run& r, const Score& s) {
  fmt::print("| {} | {} | {:.2f} | {} | {} / {} | {} | {} | {} | {:.2f} | {:.2f} | {:.3f} | {:.3f} |\n", who, run,
             r.seconds, s.cylinders, s.found, s.pipes, s.missed, s.duplicated, s.spurious, Median(s.radius_mm),
             Max(s.radius_mm), Median(s.axis_deg), Max(s.axis_deg));
}

}  // namespace
}  // namespace asbuilt::bench

int main(int argc, char** argv) {
  using namespace asbuilt;
  using namespace asbuilt::bench;
  CLI::App app{"AsBuilt automatic cylinder detection beside CloudCompare's RANSAC on a scanned rack"};
  size_t points = 1000000;
  uint64_t seed = 7;
  int runs = 3, threads = 0;
  std::string out = "auto-cylinders-bench", cloudcompare = "CloudCompare";
  app.add_option("--points", points, "points of the scanned rack");
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--runs", runs, "runs of each program (determinism)")->check(CLI::Range(1, 20));
  app.add_option("--out", out, "folder for cloud.ply, truth.json and CloudCompare's output");
  app.add_option("--cloudcompare", cloudcompare, "CloudCompare executable ('' = skip it)");
  app.add_option("--threads", threads, "AsBuilt threads (0 = all cores)");
  CLI11_PARSE(app, argc, argv);

  fs::create_directories(out);
  const std::string dir = fs::absolute(out).string();
  const Rack rack = MakeRack(points, seed);
  if (Status s = synth::WriteTruthJson(rack.truth, dir + "/truth.json"); !s.ok()) Fail(s.error().ToString());
  const std::vector<TruthPipe> truth = TruthPipes(rack, 1500);
  const int counted = static_cast<int>(std::count_if(truth.begin(), truth.end(), [](auto& p) { return p.counted; }));
  const KdTree tree(rack.cloud.positions());
  fmt::print("# Automatic cylinders: AsBuilt DetectCylinders beside CloudCompare RANSAC\n\n");
  fmt::print("{} points (synth pipe rack, seed {}, 2 mm range noise, 10 % outliers), {} straight pipes with >= 1500 "
             "points in the truth; spacing {:.1f} mm, noise {:.2f} mm; preparation (PrepareSurfaces) {:.2f} s, not "
             "counted below; {} threads\n\n",
             rack.cloud.size(), seed, counted, rack.scale.spacing * 1e3, rack.scale.noise * 1e3, rack.prepare_seconds,
             ResolveThreadCount(threads));

  CylinderDetectionOptions options;
  options.threads = threads;
  std::vector<Run> ours;
  CylinderDetectionReport report;
  for (int k = 0; k < runs; ++k) ours.push_back(RunAsBuilt(rack, tree, options, report));
  if (!ours.front().ok) Fail("DetectCylinders: " + ours.front().failure);

  // CloudCompare twice: with AsBuilt's thresholds, and with its own defaults.
  std::vector<Run> theirs[2];
  const char* config_name[2] = {"CloudCompare 2.11, same normals and thresholds",
                                "CloudCompare 2.11, its own normals and defaults"};
  std::string cc_status;
  if (!cloudcompare.empty()) {
    const std::string cloud_path = dir + "/cloud.ply";
    WriteCloudForCloudCompare(rack, cloud_path);
    CloudCompareSettings cc;
    cc.executable = cloudcompare;
    cc.epsilon = report.distance_threshold_m;
    cc.bitmap_epsilon = std::max(4.0 * rack.scale.spacing, 2.0 * report.distance_threshold_m);
    cc.normal_deg = options.normal_threshold_deg;
    cc.probability = options.miss_probability;
    cc.support = report.min_inliers;
    cc.normal_radius = 4.0 * rack.scale.spacing;
    for (int c = 0; c < 2 && cc_status.empty(); ++c) {
      cc.defaults = c == 1;
      for (int k = 0; k < runs; ++k) {
        theirs[c].push_back(RunCloudCompare(cc, cloud_path, fmt::format("{}/cc_{}_run{}", dir, c ? "defaults" : "same", k + 1)));
        if (!theirs[c].back().ok) {
          cc_status = theirs[c].back().failure;
          theirs[0].clear();
          theirs[1].clear();
          break;
        }
      }
    }
    fmt::print("Same thresholds: distance {:.2f} mm, normal deviation {} deg, bitmap/connectivity cell {:.1f} mm, "
               "minimum support {} points, miss probability {}; planes and cylinders. Out of the box: CloudCompare's "
               "octree normals (radius {:.1f} mm) and its default thresholds (from the cloud's extent).\n\n",
               cc.epsilon * 1e3, cc.normal_deg, cc.bitmap_epsilon * 1e3, cc.support, cc.probability,
               cc.normal_radius * 1e3);
  }

  fmt::print("| program | run | seconds | cylinders | pipes found once | missed | duplicated | spurious | radius "
             "error median mm | max mm | axis error median deg | max deg |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < runs; ++k) PrintRow("AsBuilt", k + 1, ours[k], Evaluate(truth, ours[k].found));
  for (int c = 0; c < 2; ++c) {
    for (size_t k = 0; k < theirs[c].size(); ++k) {
      PrintRow(config_name[c], static_cast<int>(k + 1), theirs[c][k], Evaluate(truth, theirs[c][k].found));
    }
  }
  fmt::print("\nAsBuilt, run 1, per truth pipe: {}\n", fmt::join(Evaluate(truth, ours.front().found).per_pipe, "; "));
  bool ours_same = true;
  for (const auto& r : ours) ours_same = ours_same && SameCylinders(r.found, ours.front().found);
  fmt::print("\nAsBuilt: {} planes, {} rejected cylinder candidates, {} merged pieces, {} candidates drawn; last "
             "run: sampling {:.2f} s, extraction {:.2f} s (planes {:.2f} s), merging and trimming {:.2f} s; the {} runs {}.\n",
             report.planes, report.rejected, report.merged, report.candidates, report.sampling_seconds,
             report.extraction_seconds, report.plane_extraction_seconds, report.finishing_seconds, runs, ours_same ? "are identical" : "DIFFER");
  if (theirs[0].empty()) {
    fmt::print("CloudCompare: not run ({})\n", cloudcompare.empty() ? "--cloudcompare ''" : cc_status);
    return 0;
  }
  auto mean_seconds = [](const std::vector<Run>& rs) {
    double sum = 0.0;
    for (const auto& r : rs) sum += r.seconds;
    return sum / static_cast<double>(rs.size());
  };
  const Score a = Evaluate(truth, ours.front().found);
  for (int c = 0; c < 2; ++c) {
    bool same = true;
    for (const auto& r : theirs[c]) same = same && SameCylinders(r.found, theirs[c].front().found);
    const Score b = Evaluate(truth, theirs[c].front().found);
    fmt::print("{}: the {} runs {}. CloudCompare / AsBuilt: time {:.2f}x (mean over the runs), radius error median "
               "{:.2f}x, max {:.2f}x (first runs); cylinders per well-seen truth pipe {:.2f} vs {:.2f}.\n",
               config_name[c], runs, same ? "are identical" : "differ", mean_seconds(theirs[c]) / mean_seconds(ours),
               Median(b.radius_mm) / Median(a.radius_mm), Max(b.radius_mm) / Max(a.radius_mm),
               static_cast<double>(b.cylinders) / counted, static_cast<double>(a.cylinders) / counted);
  }
  return 0;
}
