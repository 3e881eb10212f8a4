#include "server/handlers/automatic_pipes.h"

#include <string>

#include "core/fitting/cylinder_detection.h"
#include "core/fitting/pipe_ends.h"
#include "core/fitting/pipe_trimming.h"

namespace asbuilt::handlers {

Result<std::vector<FittedPipe>> DetectPipes(const PreparedCloud& prepared, const v1::FitPipesParams& params,
                                            const SnapOptions& snap, int threads, const Progress& progress) {
  CylinderDetectionOptions options;
  options.threads = threads;
  if (params.gap_threshold() > 0) options.gap_threshold_m = params.gap_threshold();
  auto detected = DetectCylinders(prepared.cloud, *prepared.tree, prepared.scale, {}, options, progress);
  if (!detected.ok()) return detected.error();
  TrimOptions trim;
  if (params.gap_threshold() > 0) trim.gap_threshold_m = params.gap_threshold();
  if (params.min_segment_length() > 0) trim.min_segment_length_m = params.min_segment_length();
  std::vector<FittedPipe> pipes;
  for (size_t i = 0; i < detected->size(); ++i) {
    DetectedCylinder& d = (*detected)[i];
    FittedPipe pipe;
    pipe.id = "A";  // appended, not "A" + ...: GCC 12 -O3 false -Wrestrict (bug 105329)
    pipe.id += std::to_string(i + 1);
    pipe.verdict = d.verdict;
    pipe.has_fit = true;
    pipe.fit.cylinder = d.cylinder;
    pipe.fit.rms_m = d.rms;
    pipe.fit.max_deviation_m = d.max_deviation;
    pipe.fit.arc_deg = d.arc_deg;
    pipe.fit.inliers = std::move(d.inliers);
    auto snapped = SnapToCatalog(d.cylinder.radius, snap);
    if (!snapped.ok()) return snapped.error();
    pipe.snap = *snapped;
    // As for picked pipes, with no pick: every piece is kept, cut at flange
    // joints and tees, ends moved back at elbows and reducers.
    auto ends = TrimPipeEnds(prepared.cloud, *prepared.tree, prepared.scale, pipe.fit.inliers, pipe.fit.cylinder, {},
                             trim);
    if (!ends.ok()) return ends.error();
    pipe.segments = std::move(ends->segments);
    pipe.end_kinds = std::move(ends->end_kinds);
    if (pipe.segments.empty()) continue;  // shorter than min_segment_length: not a pipe to report
    pipes.push_back(std::move(pipe));
  }
  return pipes;
}

}  // namespace asbuilt::handlers
