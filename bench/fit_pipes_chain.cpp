#include "bench/fit_pipes_chain.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <string>

#include "core/fitting/pipe_ends.h"
#include "core/geometry/duplicate_removal.h"
#include "core/segmentation/surface_preparation.h"

namespace asbuilt::bench {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

[[noreturn]] void Fail(const char* stage, const Error& e) {
  fmt::print(stderr, "bench: {} failed: {}\n", stage, e.ToString());
  std::exit(1);
}

}  // namespace

PreparedSite PrepareLikeFitPipes(PointCloud input, int threads) {
  PreparedSite site;
  auto start = Clock::now();
  auto duplicates = FindNearDuplicates(input);
  if (!duplicates.ok()) Fail("FindNearDuplicates", duplicates.error());
  site.cloud = duplicates->removed > 0 ? input.Gather(duplicates->kept) : std::move(input);
  input = PointCloud();
  site.duplicates_removed = duplicates->removed;
  site.duplicates_s = SecondsSince(start);

  // FittingPreparationOptions' defaults (server/handlers/fitting_preparation.h).
  SurfacePreparationOptions surface;
  surface.regions.k = 30;
  surface.regions.smoothness_deg = 3.0;
  surface.regions.curvature_threshold = 0.0;
  surface.regions.min_region_size = 50;
  surface.regions.threads = threads;
  start = Clock::now();
  auto surfaces = PrepareSurfaces(site.cloud, surface);
  if (!surfaces.ok()) Fail("PrepareSurfaces", surfaces.error());
  site.cloud.labels() = std::move(surfaces->regions.labels);
  site.regions = std::move(surfaces->regions.regions);
  site.surfaces_s = SecondsSince(start);

  start = Clock::now();
  site.tree = std::make_unique<KdTree>(site.cloud.positions());
  site.tree_s = SecondsSince(start);

  start = Clock::now();
  CloudScaleOptions scale_options;
  scale_options.threads = threads;
  auto scale = EstimateCloudScale(site.cloud, *site.tree, scale_options);
  if (!scale.ok()) Fail("EstimateCloudScale", scale.error());
  site.scale = *scale;
  site.scale_s = SecondsSince(start);
  return site;
}

void PreferMajorityStandard(std::span<SnapResult* const> snaps) {
  std::map<std::string, int> votes;
  for (const SnapResult* snap : snaps) {
    if (snap->snapped()) ++votes[snap->size->standard];
  }
  if (votes.size() < 2) return;
  const auto best = std::max_element(votes.begin(), votes.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  SnapOptions site;
  site.standards = {best->first};
  for (SnapResult* snap : snaps) {
    if (snap->snapped() && snap->size->standard == best->first) continue;
    auto resnapped = SnapToCatalog(snap->fitted_radius_m, site);
    if (resnapped.ok() && resnapped->snapped()) *snap = *resnapped;
  }
}

namespace {

// FitPick for each pick; the job keeps the picks that give a cylinder and
// the first refusal's reason.
void FitPicks(const PreparedSite& site, std::span<const Eigen::Vector3d> picks, ObjectFit& out) {
  std::string first_refusal;
  for (size_t i = 0; i < picks.size(); ++i) {
    auto fit = FitPick(site.cloud, *site.tree, site.scale, picks[i]);
    if (!fit.ok()) {
      if (first_refusal.empty()) first_refusal = fmt::format("refused: pick {}: {}", i, fit.error().message);
      continue;
    }
    if (!fit->has_cylinder) {
      if (first_refusal.empty()) first_refusal = fit->verdict.reason;
      continue;
    }
    out.sections.push_back(PickSection{fit->cylinder, std::move(fit->band)});
  }
  if (out.sections.empty()) out.verdict.reason = first_refusal.empty() ? "refused: no pick" : first_refusal;
}

}  // namespace

ObjectFit FitObjectLikeFitPipes(const PreparedSite& site, std::span<const Eigen::Vector3d> picks) {
  ObjectFit out;
  auto start = Clock::now();
  FitPicks(site, picks, out);
  out.picks_s = SecondsSince(start);
  if (out.sections.empty()) return out;

  start = Clock::now();
  // As the job: grown along the axis through the tree (no region).
  auto joined = FitMultiPickPipe(site.cloud, *site.tree, out.sections);
  out.multi_s = SecondsSince(start);
  if (!joined.ok()) Fail("FitMultiPickPipe", joined.error());
  out.region = joined->grown;  // what the fit grew over: the picked region PCL gets too
  out.verdict = joined->verdict;
  if (!joined->verdict.confident && joined->verdict.refused()) return out;
  out.fit = std::move(joined->fit);
  out.has_fit = true;

  start = Clock::now();
  auto snapped = SnapToCatalog(out.fit.cylinder.radius);
  out.snap_s = SecondsSince(start);
  if (!snapped.ok()) Fail("SnapToCatalog", snapped.error());
  out.snap = *snapped;

  start = Clock::now();
  auto ends = TrimPipeEnds(site.cloud, *site.tree, site.scale, out.fit.inliers, out.fit.cylinder, picks);
  out.trim_s = SecondsSince(start);
  if (!ends.ok()) Fail("TrimPipeEnds", ends.error());
  out.segments = std::move(ends->segments);
  if (out.segments.empty() && out.verdict.confident) out.verdict = FitVerdict::Flagged("no segment long enough");
  return out;
}

}  // namespace asbuilt::bench
