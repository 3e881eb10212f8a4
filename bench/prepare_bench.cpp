// Preparation of a dataset (issue 4, method step 1): AsBuilt's PCA normals +
// region growing beside PCL's NormalEstimationOMP + RegionGrowing, with the
// same k, smoothness, curvature threshold and minimum region size, on the
// same points in the same order, in one run.
//
//   asbuilt-bench-prepare [--points 1000000,5000000] [--threads 2] [--repeat 1] [--morton] [--only-asbuilt]
//
// The cloud is a generated site (bench_scene.h: a georeferenced pipe rack
// scanned by the TLS simulator, scan order). The curvature threshold is the
// one AsBuilt derives from the measured noise; PCL gets the same value.
// Ratios > 1 mean AsBuilt is faster. Region agreement: points in mutually
// best-matching regions over points labelled by either (region_agreement.h).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <vector>

#include "bench/bench_scene.h"
#include "bench/reference_libraries.h"
#include "core/geometry/morton_order.h"
#include "core/segmentation/region_agreement.h"
#include "core/segmentation/surface_preparation.h"

namespace asbuilt::bench {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Agreement(const RegionAgreement& a) {
  return fmt::format("{:.2f} % ({} / {} regions, {} identical)", 100.0 * a.agreement, a.regions_a, a.regions_b,
                     a.identical_regions);
}

void Compare(PointCloud cloud, int threads, const char* order, bool only_asbuilt) {
  const double n = static_cast<double>(cloud.size());
  SurfacePreparationOptions options;  // k 50, 1.8 deg, threshold from the noise, min 50
  options.regions.threads = threads;
  auto start = std::chrono::steady_clock::now();
  auto ours = PrepareSurfaces(cloud, options);
  const double ours_s = Seconds(start);
  if (!ours.ok()) {
    fmt::print(stderr, "bench: PrepareSurfaces failed: {}\n", ours.error().ToString());
    std::exit(1);
  }
  if (only_asbuilt) {
    fmt::print("\n{:.1f} M points, {} order, {} threads: AsBuilt PrepareSurfaces {:.2f} s, {} regions\n", n / 1e6,
               order, threads, ours_s, ours->regions.regions.size());
    return;
  }
  const RegionGrowingOptions& rg = options.regions;
  const double threshold = ours->regions.curvature_threshold;
  const PclPreparation pcl = PclNormalsAndRegionGrowing(cloud.positions(), rg.k, threads, rg.smoothness_deg,
                                                        threshold, rg.min_region_size);
  std::vector<int32_t> pcl_on_ours;
  const double pcl_rg_on_ours = PclRegionGrowing(cloud.positions(), cloud.normals(), cloud.curvature(), rg.k,
                                                 rg.smoothness_deg, threshold, rg.min_region_size, pcl_on_ours);
  const double pcl_s = pcl.normals_seconds + pcl.regions_seconds;

  fmt::print("\n## Preparation, {:.1f} M points, {} order, {} threads\n\n", n / 1e6, order, threads);
  fmt::print("k {}, smoothness {} deg, curvature threshold {:.4f} (from the measured noise {:.2f} mm, "
             "spacing {:.1f} mm), min region {} points\n\n",
             rg.k, rg.smoothness_deg, threshold, 1000 * ours->scale.noise, 1000 * ours->scale.spacing,
             rg.min_region_size);
  fmt::print("| implementation | seconds | AsBuilt speed-up | regions | agreement with AsBuilt |\n|---|---|---|---|---|\n");
  fmt::print("| AsBuilt PrepareSurfaces (Z-order copy, k-d tree, noise, normals, regions) | {:.2f} | - | {} | - |\n", ours_s,
             ours->regions.regions.size());
  fmt::print("| PCL NormalEstimationOMP + RegionGrowing | {:.2f} ({:.2f} + {:.2f}) | {:.2f}x | {} | {} |\n", pcl_s,
             pcl.normals_seconds, pcl.regions_seconds, pcl_s / ours_s,
             CompareRegionLabels(ours->regions.labels, pcl.labels).regions_b,
             Agreement(CompareRegionLabels(ours->regions.labels, pcl.labels)));
  fmt::print("| PCL RegionGrowing on AsBuilt's normals | {:.2f} | - | {} | {} |\n", pcl_rg_on_ours,
             CompareRegionLabels(ours->regions.labels, pcl_on_ours).regions_b,
             Agreement(CompareRegionLabels(ours->regions.labels, pcl_on_ours)));
}

}  // namespace
}  // namespace asbuilt::bench

int main(int argc, char** argv) {
  using namespace asbuilt;
  CLI::App app{"AsBuilt preparation (normals + region growing) against PCL"};
  std::vector<size_t> sizes = {1'000'000, 5'000'000};
  int threads = 2;
  bool morton = false;
  bool only_asbuilt = false;
  uint64_t seed = 1;
  int repeat = 1;
  app.add_option("--points", sizes, "cloud sizes")->delimiter(',');
  app.add_option("--repeat", repeat, "comparisons a size (each prints its table: the spread shows the noise)")
      ->check(CLI::Range(1, 100));
  app.add_option("--threads", threads, "threads (AsBuilt and PCL's NormalEstimationOMP; RegionGrowing has one)");
  app.add_flag("--morton", morton, "also run on the Morton-sorted cloud");
  app.add_option("--seed", seed, "scene seed");
  app.add_flag("--only-asbuilt", only_asbuilt, "time AsBuilt alone (no PCL run, no ratios)");
  CLI11_PARSE(app, argc, argv);

  fmt::print("# AsBuilt preparation benchmark\n\n{}\n", bench::BenchSceneDescription(true));
  for (const size_t points : sizes) {
    PointCloud cloud = bench::MakeBenchCloud(points, seed, /*georeferenced=*/true);
    for (int r = 0; r < repeat; ++r) bench::Compare(cloud, threads, "file (scan)", only_asbuilt);
    if (morton) {
      if (!SortMorton(cloud).ok()) return 1;
      for (int r = 0; r < repeat; ++r) bench::Compare(cloud, threads, "Morton-sorted", only_asbuilt);
    }
  }
  return 0;
}
