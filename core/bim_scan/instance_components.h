// One DBSCAN instance through steps 3 to 5 of ExtractMepComponents: its own
// cloud (the scan's points of the instance, the scan's origin), normals and
// regions (PrepareSurfaces), duct pieces from the planar faces, pipe pieces
// from the cylinder detection on the points no duct took, the fittings
// between them, and a class per point. Working per instance keeps the
// memory of the expensive steps to the largest instance, not the scan.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/bim_scan/design_priors.h"
#include "core/bim_scan/junctions.h"
#include "core/bim_scan/point_labels.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::bim_scan {

struct InstanceComponents {
  std::vector<StraightPiece> pieces;  // local frame of the scan; dead ones have t1 <= t0
  std::vector<Junction> junctions;
  InstanceLabels labels;              // per instance point, in `indices` order
  double noise = 0.0;                 // measured on the instance
};

// `indices`: the instance's points in `scan`. An instance too small or too
// degenerate to measure gives no pieces and class other for every point.
// Errors: kCancelled (and what the detectors report as a bug).
Result<InstanceComponents> ExtractInstance(const PointCloud& scan, std::span<const uint32_t> indices,
                                           const MepPriors& priors, int threads, const Progress& progress = {});

}  // namespace asbuilt::bim_scan
