#include "core/bim_scan/free_ends.h"

#include <algorithm>
#include <cmath>

#include "core/bim_scan/point_labels.h"

namespace asbuilt::bim_scan {

namespace {

// The end moved over the sorted parameters beyond it (distances from the end).
double Walk(std::vector<double>& beyond, double max_gap) {
  std::sort(beyond.begin(), beyond.end());
  double reached = 0.0;
  for (const double d : beyond) {
    if (d - reached > max_gap) break;
    reached = std::max(reached, d);
  }
  return reached;
}

}  // namespace

std::vector<std::array<bool, 2>> EndsAtFittings(const std::vector<StraightPiece>& pieces,
                                                const std::vector<Junction>& junctions) {
  std::vector<std::array<bool, 2>> at(pieces.size(), {false, false});
  for (const Junction& j : junctions) {
    for (const int k : j.pieces) {
      const StraightPiece& p = pieces[static_cast<size_t>(k)];
      const double tc = p.Param(j.centre);
      at[static_cast<size_t>(k)][std::abs(p.t1 - tc) < std::abs(p.t0 - tc) ? 1 : 0] = true;
    }
  }
  return at;
}

void ExtendFreeEnds(const PointCloud& cloud, std::vector<StraightPiece>& pieces, std::span<const int> ids,
                    const std::vector<std::array<bool, 2>>& at_fitting, double tolerance, double spacing) {
  const double max_gap = std::max(0.03, 3.0 * spacing);
  for (const int k : ids) {
    StraightPiece& piece = pieces[static_cast<size_t>(k)];
    if (piece.t1 <= piece.t0) continue;
    const bool grow0 = !at_fitting[static_cast<size_t>(k)][0], grow1 = !at_fitting[static_cast<size_t>(k)][1];
    if (!grow0 && !grow1) continue;
    StraightPiece reach = piece;
    reach.t0 -= grow0 ? kMaxFreeEndGrowth : 0.0;
    reach.t1 += grow1 ? kMaxFreeEndGrowth : 0.0;
    std::vector<double> before, after;
    for (const Eigen::Vector3f& q : cloud.positions()) {
      const Eigen::Vector3d p = q.cast<double>();
      const double t = piece.Param(p);
      if ((t >= piece.t0 && t <= piece.t1) || !OnPieceSurface(reach, p, tolerance)) continue;
      (t < piece.t0 ? before : after).push_back(t < piece.t0 ? piece.t0 - t : t - piece.t1);
    }
    if (grow0) piece.t0 -= Walk(before, max_gap);
    if (grow1) piece.t1 += Walk(after, max_gap);
  }
}

}  // namespace asbuilt::bim_scan
