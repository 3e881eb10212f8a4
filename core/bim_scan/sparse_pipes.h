// Straight pipes the cylinder detection leaves out on sparse scans: a small
// pipe high up, seen by a few hundred points at 20-50 mm spacing, has too
// few points across for PCA normals, and the efficient RANSAC draws its
// candidates from oriented points. Here the leftover points of an instance
// are split into connected clusters; in each, a RANSAC line (two points
// at least 20 cm apart, the most points within a band of the largest
// expected radius) gives an axis, the band's points projected across it a
// circle (Kasa), and the cylinder refinement of core/fitting the pipe,
// kept when its radius is in the design's range, it covers 45 deg of arc
// or more, its residuals are at the noise and it is at least 30 cm long.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/bim_scan/pipe_pieces.h"
#include "core/bim_scan/straight_piece.h"
#include "core/cloud/point_cloud.h"
#include "core/geometry/cloud_statistics.h"

namespace asbuilt::bim_scan {

// `leftover`: instance points no piece took. Deterministic for a seed.
std::vector<StraightPiece> SparsePipePieces(const PointCloud& cloud, std::span<const uint32_t> leftover,
                                            const CloudScale& scale, const PipeSearch& search, uint64_t seed = 1);

}  // namespace asbuilt::bim_scan
