#include "core/bim_scan/point_labels.h"

#include <cmath>
#include <limits>

namespace asbuilt::bim_scan {

namespace {

Eigen::AlignedBox3d PieceBounds(const StraightPiece& p, double grow) {
  Eigen::AlignedBox3d box(p.At(p.t0));
  box.extend(p.At(p.t1));
  const double r = p.is_duct() ? 0.5 * std::hypot(p.width, p.height) : p.radius;
  box.min().array() -= r + grow;
  box.max().array() += r + grow;
  return box;
}

void LabelPieces(const PointCloud& instance, const std::vector<StraightPiece>& pieces, double tolerance,
                 InstanceLabels& out, std::vector<uint8_t>& taken) {
  const auto& pos = instance.positions();
  for (size_t k = 0; k < pieces.size(); ++k) {
    const StraightPiece& piece = pieces[k];
    if (piece.t1 <= piece.t0) continue;
    const Eigen::AlignedBox3d box = PieceBounds(piece, tolerance);
    const bim::ScanClass cls = ClassOf(piece);
    for (size_t i = 0; i < pos.size(); ++i) {
      if (taken[i]) continue;
      const Eigen::Vector3d p = pos[i].cast<double>();
      if (!box.contains(p) || !OnPieceSurface(piece, p, tolerance)) continue;
      taken[i] = 1;
      out.point_class[i] = cls;
      ++out.piece_points[k];
    }
  }
}

void LabelFittings(const PointCloud& instance, const std::vector<Junction>& junctions, InstanceLabels& out,
                   const std::vector<uint8_t>& taken) {
  const auto& pos = instance.positions();
  for (size_t i = 0; i < pos.size(); ++i) {
    if (taken[i]) continue;
    const Eigen::Vector3d p = pos[i].cast<double>();
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < junctions.size(); ++j) {
      const double d = (p - junctions[j].centre).norm();
      if (d <= junctions[j].reach && d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    if (best < 0) continue;
    out.point_class[i] = ClassOf(junctions[static_cast<size_t>(best)].kind);
    ++out.junction_points[static_cast<size_t>(best)];
  }
}

}  // namespace

bim::ScanClass ClassOf(const StraightPiece& piece) {
  return piece.is_duct() ? bim::ScanClass::kDuct : bim::ScanClass::kPipe;
}

bim::ScanClass ClassOf(bim::FittingKind kind) {
  switch (kind) {
    case bim::FittingKind::kElbow: return bim::ScanClass::kElbow;
    case bim::FittingKind::kTee: return bim::ScanClass::kTee;
    case bim::FittingKind::kReducer: return bim::ScanClass::kReducer;
    default: return bim::ScanClass::kOther;
  }
}

bool OnPieceSurface(const StraightPiece& piece, const Eigen::Vector3d& p, double tolerance) {
  const Eigen::Vector3d d = p - piece.point;
  const double t = d.dot(piece.direction);
  if (t < piece.t0 - tolerance || t > piece.t1 + tolerance) return false;
  const Eigen::Vector3d radial = d - t * piece.direction;
  if (!piece.is_duct()) return std::abs(radial.norm() - piece.radius) <= tolerance;
  const double w = std::abs(radial.dot(piece.width_axis));
  const double h = std::abs(radial.dot(piece.direction.cross(piece.width_axis)));
  const double hw = 0.5 * piece.width, hh = 0.5 * piece.height;
  if (w > hw + tolerance || h > hh + tolerance) return false;
  return w >= hw - tolerance || h >= hh - tolerance;  // on a face, not inside
}

InstanceLabels LabelInstance(const PointCloud& instance, const std::vector<StraightPiece>& pieces,
                             const std::vector<Junction>& junctions, double tolerance) {
  InstanceLabels out;
  out.point_class.assign(instance.size(), bim::ScanClass::kOther);
  out.piece_points.assign(pieces.size(), 0);
  out.junction_points.assign(junctions.size(), 0);
  std::vector<uint8_t> taken(instance.size(), 0);
  LabelPieces(instance, pieces, tolerance, out, taken);
  LabelFittings(instance, junctions, out, taken);
  return out;
}

}  // namespace asbuilt::bim_scan
