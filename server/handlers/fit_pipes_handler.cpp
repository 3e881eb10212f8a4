#include "server/handlers/fit_pipes_handler.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "asbuilt/v1/jobs.pb.h"
#include "core/catalog/catalog_reader.h"
#include "core/fitting/multi_pick_pipe.h"
#include "core/fitting/pick_fit.h"
#include "core/fitting/pipe_ends.h"
#include "server/handlers/automatic_pipes.h"
#include "server/handlers/fit_pipes_outputs.h"
#include "server/handlers/fitted_pipe.h"
#include "server/handlers/fitting_preparation.h"
#include "server/handlers/job_inputs.h"

namespace asbuilt::handlers {
namespace {

Error Cancelled(const std::string& stage) { return MakeError(ErrorCode::kCancelled, "cancelled during " + stage); }

void Note(jobs::JobContext& context, storage::MessageLevel level, const std::string& text) {
  (void)context.AddMessage(level, text);
}

PickFitParams PickParams(const v1::FitPipesParams& p) {
  PickFitParams params;
  params.neighborhood_radius = p.neighborhood_radius();
  params.band_width = p.band_width();
  params.max_axis_iterations = p.max_axis_iterations();
  params.axis_convergence_deg = p.axis_convergence_deg();
  params.robust_loss_scale = p.robust_loss_scale();
  return params;
}

MultiPickOptions MultiOptions(const v1::FitPipesParams& p) {
  MultiPickOptions options;
  if (p.gap_threshold() > 0) options.gap_threshold_m = p.gap_threshold();
  options.refine.loss_scale_m = p.robust_loss_scale();
  return options;
}

TrimOptions TrimFrom(const v1::FitPipesParams& p) {
  TrimOptions options;
  if (p.gap_threshold() > 0) options.gap_threshold_m = p.gap_threshold();
  if (p.min_segment_length() > 0) options.min_segment_length_m = p.min_segment_length();
  return options;
}

class PipeFitter {
 public:
  PipeFitter(jobs::JobContext& context, const PreparedCloud& prepared, const v1::FitPipesParams& params,
             const SnapOptions& snap)
      : context_(context), prepared_(prepared), params_(params), snap_(snap) {}

  Result<FittedPipe> Fit(const v1::SeedGroup& group, const Progress& progress) {
    FittedPipe pipe;
    pipe.id = group.object_id();
    std::vector<PickSection> sections;
    std::string first_refusal;
    for (int i = 0; i < group.points_size(); ++i) {
      const auto& p = group.points(i);
      pipe.picks.emplace_back(p.x(), p.y(), p.z());
      const Eigen::Vector3d local = pipe.picks.back() - prepared_.cloud.origin();
      auto fit = FitPick(prepared_.cloud, *prepared_.tree, prepared_.scale, local, PickParams(params_),
                         progress.Sub(static_cast<double>(i) / group.points_size(),
                                      static_cast<double>(i + 1) / group.points_size()));
      if (!fit.ok()) {
        if (fit.error().code == ErrorCode::kCancelled) return fit.error();
        if (first_refusal.empty()) first_refusal = "refused: pick " + std::to_string(i) + ": " + fit.error().message;
        continue;
      }
      if (!fit->has_cylinder) {
        if (first_refusal.empty()) first_refusal = fit->verdict.reason;
        continue;
      }
      sections.push_back(PickSection{fit->cylinder, fit->band});
    }
    if (sections.empty()) {
      pipe.verdict.reason = first_refusal.empty() ? "refused: no pick" : first_refusal;
      return pipe;
    }
    // Grown along the axis, not inside one coarse region: region growing
    // splits a noisy pipe into several regions (a third of the pipe each,
    // measured by bench/pick_accuracy), and the growth along the axis keeps
    // other surfaces out by distance and normal.
    auto joined = FitMultiPickPipe(prepared_.cloud, *prepared_.tree, sections, MultiOptions(params_));
    if (!joined.ok()) return MakeError(joined.error().code, "object " + pipe.id + ": " + joined.error().message);
    pipe.verdict = joined->verdict;
    if (!joined->note.empty()) {
      (void)context_.AddMessage(storage::MessageLevel::kWarning, "object " + pipe.id + ": " + joined->note);
    }
    if (!joined->verdict.confident && joined->verdict.refused()) return pipe;
    pipe.fit = joined->fit;
    pipe.has_fit = true;
    auto snapped = SnapToCatalog(pipe.fit.cylinder.radius, snap_);
    if (!snapped.ok()) return MakeError(snapped.error().code, "object " + pipe.id + ": " + snapped.error().message);
    pipe.snap = *snapped;
    // Trimmed to the inliers, cut at flange joints (the growth bridges them
    // like a shadow) and each end moved back to where an elbow or a reducer
    // leaves the cylinder (core/fitting/pipe_ends.h).
    std::vector<Eigen::Vector3d> local_picks;
    for (const Eigen::Vector3d& p : pipe.picks) local_picks.push_back(p - prepared_.cloud.origin());
    auto ends = TrimPipeEnds(prepared_.cloud, *prepared_.tree, prepared_.scale, pipe.fit.inliers, pipe.fit.cylinder,
                             local_picks, TrimFrom(params_));
    if (!ends.ok()) return MakeError(ends.error().code, "object " + pipe.id + ": " + ends.error().message);
    pipe.segments = std::move(ends->segments);
    pipe.end_kinds = std::move(ends->end_kinds);
    if (pipe.segments.empty() && pipe.verdict.confident) pipe.verdict = FitVerdict::Flagged("no segment long enough");
    return pipe;
  }

 private:
  jobs::JobContext& context_;
  const PreparedCloud& prepared_;
  const v1::FitPipesParams& params_;
  const SnapOptions& snap_;
};

// A plant is built to one sizing standard, but near-equal sizes of two
// standards (NPS 5, OD 141.3 mm, and DN 125, OD 139.7 mm) are closer than
// a scan's radius bias. Without a site catalog or standards named by the
// client, the standard most confident pipes snap to is taken as the
// site's, and every pipe within tolerance of a size of it snaps there.
// Returns the standard when it changed any pipe's size.
std::optional<std::string> PreferSiteStandard(std::vector<FittedPipe>& pipes, const SnapOptions& snap) {
  if (!snap.standards.empty() || snap.site_catalog != nullptr) return std::nullopt;
  std::map<std::string, int> votes;
  for (const FittedPipe& pipe : pipes)
    if (pipe.has_fit && pipe.verdict.confident && pipe.snap.snapped()) ++votes[pipe.snap.size->standard];
  // One standard among the confident pipes is still the site's: a flagged
  // pipe (seen over a narrow arc) that snapped to the other one moves too.
  if (votes.empty()) return std::nullopt;
  const auto best = std::max_element(votes.begin(), votes.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  SnapOptions site = snap;
  site.standards = {best->first};
  bool changed = false;
  for (FittedPipe& pipe : pipes) {
    if (!pipe.has_fit || (pipe.snap.snapped() && pipe.snap.size->standard == best->first)) continue;
    auto resnapped = SnapToCatalog(pipe.fit.cylinder.radius, site);
    if (!resnapped.ok() || !resnapped->snapped()) continue;
    pipe.snap = *resnapped;
    changed = true;
  }
  return changed ? std::optional<std::string>(best->first) : std::nullopt;
}

std::string Describe(const FittedPipe& pipe) {
  if (!pipe.has_fit) return fmt::format("{}: {}", pipe.id, pipe.verdict.reason);
  const std::string size = pipe.snap.snapped() ? pipe.snap.size->standard + " " + pipe.snap.size->nominal : "unsnapped";
  return fmt::format("{}: {} r = {:.1f} mm ({}), {} segment(s), {} inliers, rms {:.2f} mm", pipe.id,
                     pipe.verdict.confident ? "pipe" : pipe.verdict.reason, pipe.fit.cylinder.radius * 1e3, size,
                     pipe.segments.size(), pipe.fit.inliers.size(), pipe.fit.rms_m * 1e3);
}

}  // namespace

Status FitPipesHandler::Run(jobs::JobContext& context) {
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const v1::FitPipesParams& params = request->params().fit_pipes();
  auto input = ResolveJobInput(context.store(), context.blobs(), request->inputs(0), "inputs[0]");
  if (!input.ok()) return input.error();
  if (input->kind && *input->kind != storage::DatasetKind::kPointCloud) {
    return MakeError(ErrorCode::kFailedPrecondition, DescribeInput(*input) + " is not a point cloud");
  }
  SnapOptions snap;
  if (params.snap_tolerance() > 0) snap.tolerance_m = params.snap_tolerance();
  snap.standards.assign(params.standards().begin(), params.standards().end());
  snap.site_catalog_only = params.site_catalog_only();
  std::optional<catalog::CatalogFile> site;
  if (params.has_site_catalog()) {
    auto catalog_input = ResolveJobInput(context.store(), context.blobs(), params.site_catalog(),
                                         "params.fit_pipes.site_catalog");
    if (!catalog_input.ok()) return catalog_input.error();
    auto read = catalog::ReadPipeCatalogFile(catalog_input->path);
    if (!read.ok()) return MakeError(read.error().code, DescribeInput(*catalog_input) + ": " + read.error().message);
    site = std::move(*read);
    snap.site_catalog = &site->catalog;
  }

  const Progress& progress = context.progress();
  FittingPreparationOptions preparation;
  preparation.threads = context.threads();
  auto prepared = PrepareForFitting(context, *input, preparation, progress.Sub(0.0, 0.6));
  if (!prepared.ok()) return prepared.error();
  Note(context, storage::MessageLevel::kInfo,
       fmt::format("{} {}: {} points, {} regions, spacing {:.1f} mm, noise {:.2f} mm{}",
                   prepared->from_cache ? "preparation reused for" : "prepared", DescribeInput(*input),
                   prepared->cloud.size(), prepared->regions.size(), prepared->scale.spacing * 1e3,
                   prepared->scale.noise * 1e3,
                   prepared->duplicates_removed > 0
                       ? fmt::format(", {} near-duplicates removed", prepared->duplicates_removed)
                       : ""));

  std::vector<FittedPipe> pipes;
  if (request->seeds_size() == 0) {
    // Automatic mode: every cylinder in the cloud.
    if (!progress.Update("detect cylinders", 0.6)) return Cancelled("detect cylinders");
    auto detected = DetectPipes(*prepared, params, snap, context.threads(), progress.Sub(0.6, 0.9));
    if (!detected.ok()) return detected.error();
    pipes = std::move(*detected);
    Note(context, storage::MessageLevel::kInfo, fmt::format("automatic mode: {} cylinders found", pipes.size()));
    for (const FittedPipe& pipe : pipes) Note(context, storage::MessageLevel::kInfo, Describe(pipe));
  }
  PipeFitter fitter(context, *prepared, params, snap);
  const int groups = request->seeds_size();
  for (int g = 0; g < groups; ++g) {
    const double from = 0.6 + 0.3 * g / groups;
    const double to = 0.6 + 0.3 * (g + 1) / groups;
    if (!progress.Update("fit " + request->seeds(g).object_id(), from)) return Cancelled("fit");
    auto pipe = fitter.Fit(request->seeds(g), progress.Sub(from, to));
    if (!pipe.ok()) return pipe.error();
    Note(context, pipe->verdict.confident ? storage::MessageLevel::kInfo : storage::MessageLevel::kWarning,
         Describe(*pipe));
    pipes.push_back(std::move(*pipe));
  }
  if (auto standard = PreferSiteStandard(pipes, snap)) {
    Note(context, storage::MessageLevel::kInfo,
         "sizes snapped to " + *standard + ", the standard most pipes match (name standards or a site catalog to choose)");
  }
  if (!progress.Update("write", 0.9)) return Cancelled("write");
  return WriteFitPipesOutputs(context, *prepared, *input, pipes, progress.Sub(0.9, 1.0));
}

}  // namespace asbuilt::handlers
