// Straight rectangular ducts of one instance, from planar faces (regions of
// the region growing that fit a plane within the noise). A scanner below
// the ceiling sees a duct's bottom and one or both sides, rarely its top,
// so a duct piece is built from a vertical face: its axis is horizontal in
// the face, its extent the face's; the bottom face beside it (at the
// face's lower edge) says on which side the duct is and how wide it is
// (contiguous occupancy across, from the face), a parallel face at that
// width (the other side) makes the width the distance between the two
// planes; the height is from the bottom plane to the faces' top edge (the
// oriented bounding box of the paper, with the planes as its sides).
// Pieces of one duct from its two sides, or from a side split by a tee's
// opening, are merged. Vertical duct risers are not handled (a riser's
// faces are all vertical and have no bottom).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/geometry/cloud_statistics.h"

namespace asbuilt::bim_scan {

struct DuctSearch {
  double min_side_m = 0.08;  // smallest width or height of a duct
  double max_side_m = 2.5;
  // The design's rectangular sections (width, height): a side seen only in
  // its lower part (the stations below, pipes in the way) gives too low a
  // top; a height more than 3 cm under the design height of a section of
  // the same width (10 %) takes that height (a prior on sizes).
  std::vector<Eigen::Vector2d> sections;
};

// The measured height, or the design height it falls short of (see above).
double CompletedHeight(double width, double height, const DuctSearch& search);

// `regions`: the instance's region-growing regions (point indices). Needs
// nothing else from the cloud than positions.
std::vector<StraightPiece> DetectDuctPieces(const PointCloud& instance, const CloudScale& scale,
                                            const std::vector<std::vector<uint32_t>>& regions,
                                            const DuctSearch& search);

}  // namespace asbuilt::bim_scan
