// The report.json entry of one fitted pipe (issue 4, "Outputs of a job"),
// in GLOBAL coordinates: the cloud's double origin plus the local
// (float-offset) cylinder, added in double so georeferenced coordinates
// (x = 500000) keep their millimetres. The schema is documented in
// docs/algorithms-fitting-pipes.md; integrators script against it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/fitting/catalog_snap.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/fit_verdict.h"
#include "core/fitting/pipe_ends.h"

namespace asbuilt {

struct PipeReportSegment {
  PipeSegment segment;  // local
  size_t inliers = 0;
  // What each end meets (PipeEndKindName: "open", "joint", "departure", "tee").
  std::array<PipeEndKind, 2> ends = {PipeEndKind::kOpen, PipeEndKind::kOpen};
};

struct PipeReportEntry {
  std::string id;                          // the seed object's id (or an automatic detection's)
  std::vector<Eigen::Vector3d> picks;      // global, as the seeds gave them
  FitVerdict verdict;
  // The fitted pipe (local); absent when refused. Its segments are in
  // ascending axis order along cylinder.direction.
  std::optional<Cylinder> cylinder;
  std::vector<PipeReportSegment> segments;
  std::optional<SnapResult> snap;          // absent: snapping not run
  double rms_m = 0.0;
  double max_deviation_m = 0.0;
  size_t inliers = 0;
};

// One entry as a JSON object. kInvalidArgument naming the field for an
// empty id, a non-finite origin or pick, or a pipe (cylinder set) with
// non-finite values or without segments.
Result<std::string> PipeEntryJson(const PipeReportEntry& entry, const Eigen::Vector3d& origin);

// The whole report: {"units": "m", "pipes": [entries...]}, pretty-printed.
Result<std::string> PipeReportJson(std::span<const PipeReportEntry> entries, const Eigen::Vector3d& origin);

}  // namespace asbuilt
