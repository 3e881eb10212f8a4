// The free ends of straight pieces (those not at a fitting) as far as the
// points go: the cylinder fit trims to its inliers and a duct's faces lose
// their edge points to the region growing (the curvature rises at an
// edge), so an open end stopped 1-3 cm short. Each free end moves out to
// the last point on the piece's surface that is contiguous with it (no gap
// longer than 3 cm or 3 spacings), never more than kMaxFreeEndGrowth.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/bim_scan/junctions.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"

namespace asbuilt::bim_scan {

inline constexpr double kMaxFreeEndGrowth = 0.15;  // m

// Which ends (t0: [k][0], t1: [k][1]) of the pieces end at a fitting.
std::vector<std::array<bool, 2>> EndsAtFittings(const std::vector<StraightPiece>& pieces,
                                                const std::vector<Junction>& junctions);

// Extends the free ends of pieces[ids] over the cloud's points.
void ExtendFreeEnds(const PointCloud& cloud, std::vector<StraightPiece>& pieces, std::span<const int> ids,
                    const std::vector<std::array<bool, 2>>& at_fitting, double tolerance, double spacing);

}  // namespace asbuilt::bim_scan
