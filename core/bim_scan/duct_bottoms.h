// Rectangular ducts seen from below only: the stations of a ceiling scan
// see a duct's bottom well but its sides at grazing angles or hidden behind
// the pipes below, so a side face may hold too few points for a region.
// A horizontal planar region that is a straight strip (five slices along
// its long axis all of one width and centre) of a duct's width is a duct
// piece: axis and width from the strip, height from the highest points on
// the two vertical planes through its edges (the sides' few points).
#pragma once

#include <cstdint>
#include <vector>

#include "core/bim_scan/duct_pieces.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/geometry/cloud_statistics.h"

namespace asbuilt::bim_scan {

// Pieces from the points of horizontal regions that `found` (the pieces
// built from side faces) does not cover. A strip without points on its
// sides (no height) gives none.
std::vector<StraightPiece> DuctsFromBottoms(const PointCloud& cloud, const CloudScale& scale,
                                            const std::vector<std::vector<uint32_t>>& regions,
                                            const std::vector<StraightPiece>& found, const DuctSearch& search);

}  // namespace asbuilt::bim_scan
