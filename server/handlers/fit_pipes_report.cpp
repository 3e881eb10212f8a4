#include "server/handlers/fit_pipes_report.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "core/fitting/pipe_report.h"

namespace asbuilt::handlers {
namespace {

PipeReportEntry EntryOf(const FittedPipe& pipe) {
  PipeReportEntry entry;
  entry.id = pipe.id;
  entry.picks = pipe.picks;
  entry.verdict = pipe.verdict;
  // A fit without a segment long enough has no extent to report.
  if (pipe.has_fit && !pipe.segments.empty()) {
    entry.cylinder = pipe.fit.cylinder;
    for (size_t k = 0; k < pipe.segments.size(); ++k) {
      PipeReportSegment segment{pipe.segments[k].segment, pipe.segments[k].inliers.size()};
      if (k < pipe.end_kinds.size()) segment.ends = pipe.end_kinds[k];
      entry.segments.push_back(segment);
    }
    entry.snap = pipe.snap;
    entry.rms_m = pipe.fit.rms_m;
    entry.max_deviation_m = pipe.fit.max_deviation_m;
    entry.inliers = pipe.fit.inliers.size();
  }
  return entry;
}

double Mm(double metres) { return std::round(metres * 1e5) / 1e5; }

}  // namespace

Result<std::string> FitPipesReportJson(const PreparedCloud& prepared, const ResolvedInput& input,
                                       const std::vector<FittedPipe>& pipes) {
  std::vector<PipeReportEntry> entries;
  for (const auto& pipe : pipes) entries.push_back(EntryOf(pipe));
  auto text = PipeReportJson(entries, prepared.cloud.origin());
  if (!text.ok()) return text.error();
  // The job's own context beside the pipes (core's report knows no jobs).
  nlohmann::json report = nlohmann::json::parse(*text);
  report["input"] = {{"name", input.display_name}, {"sha256", input.sha256}, {"points", prepared.cloud.size()}};
  report["crs"] = prepared.cloud.coordinate_system().crs;
  report["preparation"] = {{"cached", prepared.from_cache},
                           {"spacing", Mm(prepared.scale.spacing)},
                           {"noise", Mm(prepared.scale.noise)},
                           {"regions", prepared.regions.size()}};
  return report.dump(2) + "\n";
}

}  // namespace asbuilt::handlers
