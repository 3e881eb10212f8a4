// One DBSCAN instance through step 3 of ExtractMepComponents: its own cloud
// (the scan's points of the instance, the scan's origin), normals and
// regions (PrepareSurfaces), large planes left out as structure (a floor
// or wall missing from the design), duct pieces from the planar faces, then pipe
// pieces from the cylinder detection on the points no duct took. Working
// per instance keeps the memory of the expensive steps to the largest
// instance, not the scan. The fittings between the pieces are found over
// all instances together (junctions.h): a shadow may cut one run into two
// instances.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/bim_scan/design_priors.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::bim_scan {

struct InstancePieces {
  std::vector<StraightPiece> pieces;  // local frame of the scan, tagged with the instance
  double noise = 0.0;                 // measured on the instance (0: too small to measure)
  // Scan indices of points on large planes no duct has (a floor, a wall or
  // a slab the design does not list): structure.
  std::vector<uint32_t> structure;
};

// `indices`: the instance's points in `scan`. An instance too small or too
// degenerate to measure gives no pieces. Errors: kCancelled (and what the
// detectors report as a bug).
Result<InstancePieces> ExtractInstancePieces(const PointCloud& scan, std::span<const uint32_t> indices, int instance,
                                             const MepPriors& priors, int threads, const Progress& progress = {});

// The positions of scan[indices] as a cloud with the scan's origin.
PointCloud InstanceCloud(const PointCloud& scan, std::span<const uint32_t> indices);

}  // namespace asbuilt::bim_scan
