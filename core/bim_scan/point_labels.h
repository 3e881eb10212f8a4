// Step 5 of ExtractMepComponents: the class of every point of an instance
// once its pieces and fittings are known. A piece's points are those within
// `tolerance` of its surface (round: the cylinder; rectangular: the
// oriented box) inside its final extent; a fitting's are the points no
// piece took within its reach of its centre (the nearest fitting's, where
// two reach); the rest are other (hangers, clutter, unexplained).
#pragma once

#include <cstdint>
#include <vector>

#include "core/bim/scan_class.h"
#include "core/bim_scan/junctions.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"

namespace asbuilt::bim_scan {

struct InstanceLabels {
  std::vector<bim::ScanClass> point_class;  // per instance point
  std::vector<int64_t> piece_points;        // per piece: points labelled
  std::vector<int64_t> junction_points;     // per junction
};

// Pieces with t1 <= t0 take no points.
InstanceLabels LabelInstance(const PointCloud& instance, const std::vector<StraightPiece>& pieces,
                             const std::vector<Junction>& junctions, double tolerance);

// Whether p lies within `tolerance` of the piece's surface, inside [t0, t1] grown by it.
bool OnPieceSurface(const StraightPiece& piece, const Eigen::Vector3d& p, double tolerance);

bim::ScanClass ClassOf(const StraightPiece& piece);
bim::ScanClass ClassOf(bim::FittingKind kind);

}  // namespace asbuilt::bim_scan
