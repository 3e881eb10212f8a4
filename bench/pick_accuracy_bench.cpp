// Accuracy of a picked pipe beside PCL's cylinder RANSAC on the same picked
// region (issue 4's benchmark "against PCL's SACMODEL_CYLINDER RANSAC (with
// normals) on the same picked regions: radius and axis error side by side").
//
//   asbuilt-bench-pick-accuracy [--seeds 3,4,5] [--step 0.1] [--isolated 12] [--threads 2]
//
// Scenes: generated pipe racks (6 pipes on the first level, 2 levels, a
// back wall, floor clutter, columns in front) scanned by the TLS simulator
// from their default stations towards the rack, so pipes are seen from one
// side, with 2 mm range noise and 10 % outliers; every straight pipe NPS
// 1/2..24 gets up to two clicks on its side facing the scanner (35 % and
// 65 % of its length). Each rack is prepared as the fit_pipes job does.
//
// Per pipe the picked region is the coarse region-growing region the job
// fits in (the one most of the picks' band points lie in). When the picks
// give no section, or the bands lie in no region, it is the region most of
// the clicks' 50 nearest points lie in, else the points within 0.3 m of the
// clicks. On that one set of points:
//   ours: FitPick per click + FitMultiPickPipe (the job's chain);
//   PCL:  NormalEstimation (k 50) + SACSegmentationFromNormals, SACMODEL_CYLINDER,
//         SAC_RANSAC, normal distance weight 0.1, 10000 iterations, distance
//         threshold 3 x the measured noise, radius limits of the sizes taken
//         (bench/reference_pcl_cylinder.cpp).
// A second part repeats the conditions of issue 4's PCL reference figure
// (isolated generated pipes, 1-3 mm noise, half of them half-occluded, 10 %
// outliers) with the same chain and the same PCL call (--isolated pipes).
// Nominal sizes: SnapToCatalog of the fitted radius, then, as the job does,
// every pipe of a scene to the standard most of them snap to.
// Errors are against the synth truth; the region columns say how much of
// the pipe the picked region holds and how much of it is the pipe (synth
// object ids). Ratios > 1 mean ours is better.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bench/fit_pipes_chain.h"
#include "bench/reference_cylinder.h"
#include "bench/truth_picks.h"
#include "core/catalog/pipe_catalog.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/synth/object_type.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt::bench {
namespace {

constexpr double kInch = 0.0254;

struct Scan {
  PointCloud cloud;
  std::vector<TruthPipe> pipes;
};

[[noreturn]] void Fail(const char* what, const Error& e) {
  fmt::print(stderr, "bench: {} failed: {}\n", what, e.ToString());
  std::exit(1);
}

// The rack of core/fitting/multi_pick_pipe_test.cpp (ScannedRack).
Scan ScanRack(uint64_t seed, double step_deg) {
  synth::PipeRackOptions rack;
  rack.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  rack.pipes = 6;
  rack.levels = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  if (!scene.ok()) Fail("BuildPipeRack", scene.error());
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.horizontal_min_deg = 0.0;
  tls.horizontal_max_deg = 180.0;
  tls.vertical_min_deg = -15.0;
  tls.vertical_max_deg = 60.0;
  tls.horizontal_step_deg = tls.vertical_step_deg = step_deg;
  tls.range_noise_sigma_m = 0.002;
  tls.outlier_fraction = 0.10;
  auto scan = synth::ScanTls(*scene, tls, seed + 100);
  if (!scan.ok()) Fail("ScanTls", scan.error());
  Scan out;
  out.pipes = ClicksOnTruthPipes(scan->cloud, synth::TruthFor(*scene, *scan), tls.stations, ClickOptions{});
  out.cloud = std::move(scan->cloud);
  // Object ids stay (FitPick ignores them): they measure the picked region.
  out.cloud.labels().clear();
  out.cloud.normals().clear();
  out.cloud.extra_fields().clear();
  return out;
}

// The picked region when the job's chain gives none (see the file comment).
std::vector<uint32_t> RegionAtClicks(const PreparedSite& site, std::span<const Eigen::Vector3d> clicks) {
  std::map<int32_t, size_t> votes;
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  for (const auto& c : clicks) {
    site.tree->Knn(c.cast<float>(), 50, idx, d2);
    for (uint32_t i : idx) {
      if (site.cloud.labels()[i] >= 0) ++votes[site.cloud.labels()[i]];
    }
  }
  if (!votes.empty()) {
    const auto best = std::max_element(votes.begin(), votes.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    return site.regions[static_cast<size_t>(best->first)];
  }
  std::vector<uint32_t> near;
  for (const auto& c : clicks) {
    site.tree->Radius(c.cast<float>(), 0.3f, idx, d2);
    near.insert(near.end(), idx.begin(), idx.end());
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  return near;
}

// One method's result on one pipe.
struct Outcome {
  bool fitted = false;
  double radius_mm = NAN, axis_deg = NAN, offset_mm = NAN;  // errors against the truth
  SnapResult snap;  // of the fitted radius, then to the scene's majority standard as the job does
  bool nominal_right = false;
  double ms = 0.0;  // whether it fitted or not
};

Outcome Compare(const TruthPipe& truth, const Cylinder& fit) {
  Outcome o;
  o.fitted = true;
  o.radius_mm = std::abs(fit.radius - truth.axis.radius) * 1e3;
  o.axis_deg = AxisAngleDeg(fit.direction, truth.axis.direction);
  o.offset_mm = DistanceToAxis(fit, AxisPoint(truth.axis, 0.5 * truth.length)) * 1e3;
  if (auto snap = SnapToCatalog(fit.radius); snap.ok()) o.snap = *snap;
  return o;
}

struct Row {
  std::string scene;
  std::string pipe, nominal, verdict;
  size_t region_points = 0;
  double coverage = 0.0;  // of the pipe's scanned points, the fraction in the region
  double purity = 0.0;    // of the region's points, the fraction on the pipe
  Outcome ours, pcl;
};

PclCylinderOptions PclOptions(const CloudScale& scale) {
  PclCylinderOptions o;
  o.distance_threshold_m = 3.0 * scale.noise;
  double lo = 1e9, hi = 0.0;
  for (const auto& size : catalog::DefaultPipeCatalog().sizes()) {
    if (size.nominal_size_m < 0.5 * kInch - 1e-9 || size.nominal_size_m > 24 * kInch + 1e-9) continue;
    lo = std::min(lo, 0.5 * size.outside_diameter_m);
    hi = std::max(hi, 0.5 * size.outside_diameter_m);
  }
  o.min_radius_m = 0.9 * lo;
  o.max_radius_m = 1.1 * hi;
  return o;
}

Row FitBoth(const std::string& scene, const PreparedSite& site, const TruthPipe& truth,
            const PclCylinderOptions& pcl_options) {
  Row row;
  row.scene = scene;
  row.pipe = truth.name;
  row.nominal = truth.nominal;
  const ObjectFit ours = FitObjectLikeFitPipes(site, truth.clicks);
  row.verdict = ours.verdict.confident ? "pipe" : ours.verdict.reason;
  if (ours.has_fit && ours.verdict.confident) row.ours = Compare(truth, ours.fit.cylinder);
  row.ours.ms = (ours.picks_s + ours.multi_s) * 1e3;
  const std::vector<uint32_t> region = ours.region.empty() ? RegionAtClicks(site, truth.clicks) : ours.region;
  row.region_points = region.size();
  size_t own = 0, own_in_region = 0;
  for (int32_t id : site.cloud.object_ids()) own += id == truth.object_id ? 1 : 0;
  for (uint32_t i : region) own_in_region += site.cloud.object_ids()[i] == truth.object_id ? 1 : 0;
  row.coverage = own > 0 ? static_cast<double>(own_in_region) / static_cast<double>(own) : 0.0;
  row.purity = region.empty() ? 0.0 : static_cast<double>(own_in_region) / static_cast<double>(region.size());
  std::vector<Eigen::Vector3f> points;
  points.reserve(region.size());
  for (uint32_t i : region) points.push_back(site.cloud.positions()[i]);
  const PclCylinderFit pcl = PclFitCylinder(points, pcl_options);
  if (pcl.found) row.pcl = Compare(truth, Cylinder{pcl.point, pcl.direction, pcl.radius});
  row.pcl.ms = (pcl.normals_seconds + pcl.fit_seconds) * 1e3;
  return row;
}

// The job snaps every confident pipe of a dataset to the standard most of
// them snap to; the same rule for both methods, then the nominal check.
void SnapLikeTheJob(std::span<Row> scene_rows) {
  for (Outcome Row::*method : {&Row::ours, &Row::pcl}) {
    std::vector<SnapResult*> snaps;
    for (Row& r : scene_rows) {
      if ((r.*method).fitted) snaps.push_back(&(r.*method).snap);
    }
    PreferMajorityStandard(snaps);
    for (Row& r : scene_rows) {
      const Outcome& o = r.*method;
      (r.*method).nominal_right = o.fitted && o.snap.snapped() && o.snap.size->nominal == r.nominal;
    }
  }
}

std::string Cell(const Outcome& o, double Outcome::*field, int precision) {
  return o.fitted ? fmt::format("{:.{}f}", o.*field, precision) : "-";
}

void PrintRow(const Row& r) {
  // The reason without its numbers: "refused: section is not a circle".
  const std::string verdict = r.verdict.substr(0, r.verdict.find(" ("));
  fmt::print("| {} | {} | {} | {} | {:.0f} | {:.0f} | {} | {} | {} | {} | {:.0f} | {} | {} | {} | {:.0f} |\n", r.scene,
             r.pipe, r.nominal, r.region_points, 100 * r.coverage, 100 * r.purity, verdict, Cell(r.ours, &Outcome::radius_mm, 2), Cell(r.ours, &Outcome::axis_deg, 3),
             Cell(r.ours, &Outcome::offset_mm, 1), r.ours.ms, Cell(r.pcl, &Outcome::radius_mm, 2),
             Cell(r.pcl, &Outcome::axis_deg, 3), Cell(r.pcl, &Outcome::offset_mm, 1), r.pcl.ms);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

struct Summary {
  int fitted = 0, nominal_right = 0;
  std::vector<double> radius_mm, axis_deg, ms;  // ms of the pipes counted, fitted or not
};

Summary Summarise(const std::vector<Row>& rows, Outcome Row::*method, bool both_only) {
  Summary s;
  for (const auto& r : rows) {
    const Outcome& o = r.*method;
    if (both_only && !(r.ours.fitted && r.pcl.fitted)) continue;
    s.ms.push_back(o.ms);
    if (!o.fitted) continue;
    ++s.fitted;
    s.nominal_right += o.nominal_right ? 1 : 0;
    s.radius_mm.push_back(o.radius_mm);
    s.axis_deg.push_back(o.axis_deg);
  }
  return s;
}

void PrintSummary(const char* title, const std::vector<Row>& rows, bool both_only) {
  const Summary ours = Summarise(rows, &Row::ours, both_only);
  const Summary pcl = Summarise(rows, &Row::pcl, both_only);
  fmt::print("\n### {}\n\n", title);
  fmt::print("| | AsBuilt | PCL | ratio PCL / AsBuilt |\n|---|---|---|---|\n");
  fmt::print("| pipes fitted (of {}) | {} | {} | |\n", ours.ms.size(), ours.fitted, pcl.fitted);
  fmt::print("| right nominal size | {} | {} | |\n", ours.nominal_right, pcl.nominal_right);
  auto line = [](const char* what, double a, double b, int precision) {
    fmt::print("| {} | {:.{}f} | {:.{}f} | {:.1f}x |\n", what, a, precision, b, precision, b / a);
  };
  line("radius error median (mm)", Quantile(ours.radius_mm, 0.5), Quantile(pcl.radius_mm, 0.5), 2);
  line("radius error max (mm)", Quantile(ours.radius_mm, 1.0), Quantile(pcl.radius_mm, 1.0), 2);
  line("axis error median (deg)", Quantile(ours.axis_deg, 0.5), Quantile(pcl.axis_deg, 0.5), 3);
  line("axis error max (deg)", Quantile(ours.axis_deg, 1.0), Quantile(pcl.axis_deg, 1.0), 3);
  line("time per pipe median (ms)", Quantile(ours.ms, 0.5), Quantile(pcl.ms, 0.5), 1);
}

std::vector<Row> RackRows(const std::vector<uint64_t>& seeds, double step_deg, int threads) {
  std::vector<Row> rows;
  for (uint64_t seed : seeds) {
    Scan scan = ScanRack(seed, step_deg);
    std::vector<TruthPipe> pipes = std::move(scan.pipes);
    const size_t points = scan.cloud.size();
    const PreparedSite site = PrepareLikeFitPipes(std::move(scan.cloud), threads);
    const PclCylinderOptions pcl_options = PclOptions(site.scale);
    fmt::print("\nrack seed {}: {} points, {} pipes clicked, noise {:.2f} mm, spacing {:.1f} mm; PCL distance "
               "threshold {:.1f} mm, radius limits {:.1f}..{:.1f} mm\n",
               seed, points, pipes.size(), site.scale.noise * 1e3, site.scale.spacing * 1e3,
               pcl_options.distance_threshold_m * 1e3, pcl_options.min_radius_m * 1e3,
               pcl_options.max_radius_m * 1e3);
    const size_t first = rows.size();
    for (const auto& pipe : pipes) rows.push_back(FitBoth(fmt::format("rack {}", seed), site, pipe, pcl_options));
    SnapLikeTheJob(std::span(rows).subspan(first));
  }
  return rows;
}

// ASME B36.10M sizes NPS 1/2..24, `count` of them evenly spread.
std::vector<const catalog::PipeSize*> SpreadSizes(int count) {
  std::vector<const catalog::PipeSize*> all;
  for (const auto& size : catalog::DefaultPipeCatalog().sizes()) {
    if (size.standard == "ASME B36.10M" && size.nominal_size_m >= 0.5 * kInch - 1e-9 &&
        size.nominal_size_m <= 24 * kInch + 1e-9) {
      all.push_back(&size);
    }
  }
  std::sort(all.begin(), all.end(), [](auto* a, auto* b) { return a->outside_diameter_m < b->outside_diameter_m; });
  std::vector<const catalog::PipeSize*> out;
  for (int k = 0; k < count && !all.empty(); ++k) out.push_back(all[static_cast<size_t>(k) * all.size() / count]);
  return out;
}

// Pipe k alone: 2 m long, 5 mm spacing, noise 1, 2, 3 mm in turn, every
// second one half-occluded (a 180 deg arc), 10 % outliers in its bounds,
// a slightly tilted axis, georeferenced; clicked at the middle of the seen arc.
Row IsolatedRow(int k, const catalog::PipeSize& size, int threads) {
  const double r = 0.5 * size.outside_diameter_m;
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.1 * std::sin(k), 0.05 * std::cos(k)).normalized();
  const double arc = k % 2 == 1 ? std::numbers::pi : 2 * std::numbers::pi;
  fitting_testing::SampleSpec spec;
  spec.spacing = 0.005;
  spec.noise = 0.001 * (1 + k % 3);
  spec.seed = 1000 + static_cast<uint64_t>(k);
  PointCloud cloud(Eigen::Vector3d(500000.0, 4000000.0, 100.0));
  cloud.positions() = fitting_testing::CylinderPoints(Eigen::Vector3d::Zero(), dir, r, 2.0, 0.0, arc, spec);
  cloud.object_ids().assign(cloud.size(), 1);
  std::mt19937_64 rng(spec.seed + 1);
  spec.outliers = 0.10;
  fitting_testing::AddOutliers(cloud.positions(), spec, rng);
  cloud.object_ids().resize(cloud.size(), synth::kNoObject);

  const Eigen::Vector3d x = dir.unitOrthogonal(), y = dir.cross(x);
  const double mid = k % 2 == 1 ? 0.5 * arc : 0.5;
  const Eigen::Vector3d target = r * (std::cos(mid) * x + std::sin(mid) * y);
  size_t best = 0;
  for (size_t i = 1; i < cloud.size(); ++i) {
    if ((cloud.positions()[i].cast<double>() - target).squaredNorm() <
        (cloud.positions()[best].cast<double>() - target).squaredNorm()) {
      best = i;
    }
  }
  TruthPipe truth{1, fmt::format("{:.0f} mm noise, {} deg", spec.noise * 1e3, arc * 180 / std::numbers::pi), size.nominal,
                  size.standard, Cylinder{-1.0 * dir, dir, r}, 2.0, {cloud.positions()[best].cast<double>()}};
  const PreparedSite site = PrepareLikeFitPipes(std::move(cloud), threads);
  return FitBoth(fmt::format("isolated {}", k), site, truth, PclOptions(site.scale));
}

void PrintTable(const std::vector<Row>& rows) {
  fmt::print("\n| scene | pipe | size | region points | % of the pipe in it | % of it on the pipe | AsBuilt verdict | "
             "AsBuilt radius mm | AsBuilt axis deg | AsBuilt axis offset mm | AsBuilt ms | PCL radius mm | PCL axis deg "
             "| PCL axis offset mm | PCL ms |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows) PrintRow(r);
  std::vector<double> coverage;
  for (const auto& r : rows) coverage.push_back(100 * r.coverage);
  fmt::print("\npicked regions: median {:.0f} % of the pipe's points (the job's coarse regions: 3 deg smoothness, "
             "k 30)\n",
             Quantile(coverage, 0.5));
  PrintSummary("every clicked pipe (errors over the pipes each method fitted, time over all)", rows, false);
  PrintSummary("the pipes both methods fitted (the same set)", rows, true);
}

void Run(const std::vector<uint64_t>& seeds, double step_deg, int isolated, int threads) {
  fmt::print("# AsBuilt pick accuracy beside PCL's SACSegmentationFromNormals cylinder\n");
  if (!seeds.empty()) {
    fmt::print("\n## Scanned racks\n\nracks: 6 + smaller second-level pipes, back wall, clutter, columns; TLS "
               "towards the rack at {} deg, 2 mm range noise, 10 % outliers; seeds {}\n",
               step_deg, fmt::join(seeds, ", "));
    PrintTable(RackRows(seeds, step_deg, threads));
  }
  if (isolated > 0) {
    fmt::print("\n## Isolated pipes (the conditions of issue 4's PCL reference)\n\n{} pipes NPS 1/2..24, 2 m, "
               "5 mm spacing, 1/2/3 mm noise, every second one half-occluded, 10 % outliers\n",
               isolated);
    std::vector<Row> rows;
    const auto sizes = SpreadSizes(isolated);
    for (size_t k = 0; k < sizes.size(); ++k) {
      rows.push_back(IsolatedRow(static_cast<int>(k), *sizes[k], threads));
      SnapLikeTheJob(std::span(rows).last(1));  // each pipe is its own dataset
    }
    PrintTable(rows);
  }
  fmt::print("\nAsBuilt time: FitPick per click + region + FitMultiPickPipe (preparation once per dataset, not "
             "counted); PCL time: NormalEstimation on the region + SACSegmentationFromNormals.\n"
             "Issue 4 targets: radius median <= 0.5 mm, max <= 2 mm; axis median <= 0.1 deg, max <= 0.2 deg. "
             "Reference (isolated pipes, issue 4): PCL median radius error 0.72 mm, max 7.0 mm, axis 0.08 deg "
             "median, 0.6 s per pipe.\n");
}

}  // namespace
}  // namespace asbuilt::bench

int main(int argc, char** argv) {
  CLI::App app{"AsBuilt pick accuracy beside PCL's cylinder RANSAC on the same picked regions"};
  std::vector<uint64_t> seeds = {3, 4, 5};
  double step_deg = 0.1;
  int isolated = 12;
  int threads = 2;
  app.add_option("--seeds", seeds, "rack seeds (none: --seeds '')")->delimiter(',');
  app.add_option("--isolated", isolated, "isolated pipes (0: none)");
  app.add_option("--step", step_deg, "scanner angular step (deg)");
  app.add_option("--threads", threads, "threads of the preparation");
  CLI11_PARSE(app, argc, argv);
  asbuilt::bench::Run(seeds, step_deg, isolated, threads);
  return 0;
}
