#include "core/bim_scan/pipe_pieces.h"

#include <algorithm>
#include <cmath>

#include "core/fitting/cylinder_detection.h"

namespace asbuilt::bim_scan {

namespace {

StraightPiece PieceOf(const DetectedCylinder& d, const PipeSegment& s, int64_t inliers) {
  StraightPiece p;
  p.kind = bim::DesignKind::kPipeSegment;
  p.point = s.cylinder.point;
  p.direction = s.cylinder.direction.normalized();
  p.radius = s.cylinder.radius;
  p.t0 = s.start;
  p.t1 = s.end;
  p.rms = d.rms;
  p.inliers = inliers;
  p.coverage = std::clamp(d.arc_deg / 180.0, 0.0, 1.0);
  return p;
}

}  // namespace

Result<std::vector<StraightPiece>> DetectPipePieces(const PointCloud& instance, const KdTree& tree,
                                                    const CloudScale& scale, std::span<const uint32_t> region,
                                                    const PipeSearch& search, const Progress& progress) {
  std::vector<StraightPiece> pieces;
  if (region.size() < 12) return pieces;
  CylinderDetectionOptions o;
  o.min_radius_m = search.min_radius_m;
  o.max_radius_m = search.max_radius_m;
  o.threads = search.threads;
  // A short pipe between two fittings is still a pipe: half a metre of a
  // small pipe seen from one side (the default) would drop it.
  o.min_inliers = static_cast<uint32_t>(std::clamp(0.4 / std::max(scale.spacing, 1e-3), 40.0, 400.0));
  auto found = DetectCylinders(instance, tree, scale, region, o, progress);
  if (!found.ok()) return found.error();
  for (const DetectedCylinder& d : *found) {
    for (const PipeSegment& s : d.segments) {
      int64_t n = 0;
      for (const uint32_t i : d.inliers) {
        const double t = AxisParameter(s.cylinder, instance.positions()[i].cast<double>());
        if (t >= s.start && t <= s.end) ++n;
      }
      pieces.push_back(PieceOf(d, s, n));
    }
  }
  return pieces;
}

}  // namespace asbuilt::bim_scan
