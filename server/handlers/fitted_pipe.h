// What the fit_pipes job found for one seed group, in the cloud's local
// frame (add the cloud's origin for the dataset's own coordinates).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/fitting/catalog_snap.h"
#include "core/fitting/cylinder_refine.h"
#include "core/fitting/fit_verdict.h"
#include "core/fitting/pipe_ends.h"
#include "core/fitting/pipe_trimming.h"

namespace asbuilt::handlers {

struct FittedPipe {
  std::string id;                        // the seed group's object_id
  std::vector<Eigen::Vector3d> picks;    // global, as the client sent them
  FitVerdict verdict;                    // confident, or the reason
  bool has_fit = false;
  CylinderFit fit;                       // the refined pipe
  SnapResult snap;
  std::vector<TrimmedSegment> segments;  // along fit.cylinder.direction
  // Per segment, what its start and end meet (empty: all open).
  std::vector<std::array<PipeEndKind, 2>> end_kinds;
};

}  // namespace asbuilt::handlers
