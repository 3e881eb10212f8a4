#include "core/bim_scan/duct_pieces.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/bim_scan/duct_bottoms.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt::bim_scan {

namespace {

using Eigen::Vector3d;

struct Face {
  PlaneFit plane;
  const std::vector<uint32_t>* points = nullptr;
  bool horizontal = false;
  Vector3d axis = Vector3d::Zero();  // vertical faces: horizontal in-plane direction
  double t0 = 0.0, t1 = 0.0;         // extent along axis (from the origin)
  double z0 = 0.0, z1 = 0.0;         // vertical extent (robust)
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::vector<Face> PlanarFaces(const PointCloud& cloud, const CloudScale& scale,
                              const std::vector<std::vector<uint32_t>>& regions) {
  const double max_rms = std::max(2.0 * scale.noise, 0.002);
  std::vector<Face> faces;
  for (const auto& r : regions) {
    if (r.size() < 30) continue;
    auto fit = FitPlaneLeastSquares(cloud.positions(), r);
    if (!fit.ok() || fit->rms > max_rms) continue;
    Face f;
    f.plane = *fit;
    f.points = &r;
    const double nz = std::abs(f.plane.normal.z());
    if (nz > 0.97) {
      f.horizontal = true;
    } else if (nz < 0.05) {
      f.axis = Vector3d::UnitZ().cross(f.plane.normal).normalized();
      std::vector<double> t, z;
      t.reserve(r.size());
      z.reserve(r.size());
      for (const uint32_t i : r) {
        const Vector3d p = cloud.positions()[i].cast<double>();
        t.push_back(f.axis.dot(p));
        z.push_back(p.z());
      }
      f.t0 = Quantile(t, 0.002);
      f.t1 = Quantile(t, 0.998);
      f.z0 = Quantile(z, 0.005);
      f.z1 = Quantile(z, 0.995);
    } else {
      continue;
    }
    faces.push_back(std::move(f));
  }
  return faces;
}

// The height of the bottom plane beside a vertical face: of the horizontal
// faces at most `window` below its lower edge (region growing loses the
// edge band, and pipes below hide the lower part of a side), the one with
// the most points beside the face's middle, within max_side of its plane.
std::optional<double> BottomHeight(const PointCloud& cloud, const Face& side, const std::vector<Face>& faces,
                                   double window, double max_side) {
  std::optional<double> best;
  size_t best_count = 0;
  const double margin = 0.1 * (side.t1 - side.t0);
  for (const Face& h : faces) {
    const double z = h.plane.centroid.z();
    if (!h.horizontal || z > side.z0 + 0.01 || z < side.z0 - window) continue;
    size_t count = 0;
    for (const uint32_t i : *h.points) {
      const Vector3d p = cloud.positions()[i].cast<double>();
      const double t = side.axis.dot(p);
      if (t >= side.t0 + margin && t <= side.t1 - margin && std::abs(side.plane.Distance(p)) < max_side) ++count;
    }
    if (count > best_count) {
      best_count = count;
      best = z;
    }
  }
  return best;
}

// Without a horizontal region (a bottom seen by few points, split into
// pieces under the region size): the densest 1 cm level of the raw points
// beside the face's middle, at most `window` below its lower edge, when it
// holds 30 points or more.
std::optional<double> RawBottomHeight(const PointCloud& cloud, const Face& side, double window, double max_side,
                                      double tol) {
  const double margin = 0.1 * (side.t1 - side.t0);
  const int bins = static_cast<int>(std::ceil((window + 0.01) / 0.01));
  std::vector<int> hist(static_cast<size_t>(bins), 0);
  std::vector<double> sum(static_cast<size_t>(bins), 0.0);
  for (const Eigen::Vector3f& q : cloud.positions()) {
    const Vector3d p = q.cast<double>();
    const double dz = side.z0 + 0.01 - p.z();
    if (dz < 0.0 || dz >= window + 0.01) continue;
    const double t = side.axis.dot(p);
    const double off = std::abs(side.plane.Distance(p));
    if (t < side.t0 + margin || t > side.t1 - margin || off <= tol || off > max_side) continue;
    const auto b = static_cast<size_t>(dz / 0.01);
    ++hist[b];
    sum[b] += p.z();
  }
  const auto peak = static_cast<size_t>(std::max_element(hist.begin(), hist.end()) - hist.begin());
  if (hist[peak] < 30) return std::nullopt;
  return sum[peak] / hist[peak];
}

// The scan points on the bottom plane beside a vertical face, within the
// middle of its extent: (t along the face's axis, across-offset along its
// normal). Raw points, not a region's: the region lost the edges.
std::vector<Eigen::Vector2d> BottomPoints(const PointCloud& cloud, const Face& side, double bottom_z, double tol) {
  std::vector<Eigen::Vector2d> out;
  const double margin = 0.1 * (side.t1 - side.t0);
  for (const Eigen::Vector3f& q : cloud.positions()) {
    const Vector3d p = q.cast<double>();
    if (std::abs(p.z() - bottom_z) > tol) continue;
    const double t = side.axis.dot(p);
    if (t < side.t0 + margin || t > side.t1 - margin) continue;
    out.emplace_back(t, side.plane.Distance(p));
  }
  return out;
}

// The top edge of a vertical face: the highest scan points on its plane
// (99.5 %) in each of five slices along it, the median of those, so that a
// hanger strap on the side (coplanar, reaching up to the slab) in one slice
// does not lift the top.
double TopHeight(const PointCloud& cloud, const Face& side, double bottom_z, double max_side, double tol) {
  constexpr int kSlices = 5;
  std::vector<std::vector<double>> z(kSlices);
  const double length = std::max(side.t1 - side.t0, 1e-6);
  for (const Eigen::Vector3f& q : cloud.positions()) {
    const Vector3d p = q.cast<double>();
    if (p.z() < bottom_z || p.z() > bottom_z + max_side || std::abs(side.plane.Distance(p)) > tol) continue;
    const double t = side.axis.dot(p);
    if (t < side.t0 || t > side.t1) continue;
    z[static_cast<size_t>(std::clamp(static_cast<int>((t - side.t0) / length * kSlices), 0, kSlices - 1))].push_back(p.z());
  }
  std::vector<double> tops;
  for (const auto& slice : z) {
    if (slice.size() >= 3) tops.push_back(Quantile(slice, 0.995));
  }
  return tops.empty() ? side.z1 : Quantile(tops, 0.5);
}

// The contiguous occupied extent of the offsets on the side given by sign,
// starting at the face: the histogram walk finds where the bottom ends to a
// bin, the points before that gap say where to the noise (99.5 %).
double ContiguousWidth(const std::vector<double>& offsets, int sign, double bin, double max_side) {
  const int bins = static_cast<int>(std::ceil(max_side / bin)) + 1;
  std::vector<int> hist(static_cast<size_t>(bins), 0);
  for (const double c : offsets) {
    const double a = c * sign;
    if (a < 0.0 || a >= max_side) continue;
    ++hist[static_cast<size_t>(a / bin)];
  }
  int last = -1, empty_run = 0;
  const int max_gap = std::max(2, static_cast<int>(std::ceil(0.03 / bin)));
  for (int b = 0; b < bins; ++b) {
    if (hist[static_cast<size_t>(b)] > 0) {
      last = b;
      empty_run = 0;
    } else if (++empty_run > max_gap) {
      break;
    }
  }
  if (last < 0) return 0.0;
  const double end = (last + 1) * bin;
  std::vector<double> inside;
  for (const double c : offsets) {
    const double a = c * sign;
    if (a >= 0.0 && a < end) inside.push_back(a);
  }
  return Quantile(inside, 0.995);
}

// The duct's side of the face (most bottom points) and its width: the
// median over five slices along the face of the contiguous width, so that
// the bottom of a joining duct (an L at an elbow, a tee's branch) in one
// slice does not widen it.
double BottomWidth(const std::vector<Eigen::Vector2d>& bottom, const Face& side, double bin, double max_side,
                   int* sign) {
  size_t positive = 0;
  for (const Eigen::Vector2d& b : bottom) positive += b.y() > 0.0 ? 1 : 0;
  *sign = 2 * positive >= bottom.size() ? 1 : -1;
  constexpr int kSlices = 5;
  std::vector<std::vector<double>> slices(kSlices);
  const double length = side.t1 - side.t0;
  for (const Eigen::Vector2d& b : bottom) {
    const int k = std::clamp(static_cast<int>((b.x() - side.t0) / length * kSlices), 0, kSlices - 1);
    slices[static_cast<size_t>(k)].push_back(b.y());
  }
  std::vector<double> widths;
  for (const auto& slice : slices) {
    if (slice.size() >= 5) widths.push_back(ContiguousWidth(slice, *sign, bin, max_side));
  }
  if (widths.empty()) return 0.0;
  std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
  return widths[widths.size() / 2];
}

// A vertical face at the given offset (within tolerance) on the duct's side.
const Face* PartnerOf(const Face& side, int sign, double width, const std::vector<Face>& faces) {
  const Face* best = nullptr;
  double best_overlap = 0.0;
  for (const Face& g : faces) {
    if (g.horizontal || &g == &side || std::abs(g.plane.normal.dot(side.plane.normal)) < 0.995) continue;
    const double offset = side.plane.Distance(g.plane.centroid) * sign;
    if (std::abs(offset - width) > std::max(0.04, 0.15 * width)) continue;
    const double ga = std::min(g.t0 * g.axis.dot(side.axis), g.t1 * g.axis.dot(side.axis));
    const double gb = std::max(g.t0 * g.axis.dot(side.axis), g.t1 * g.axis.dot(side.axis));
    const double overlap = std::min(gb, side.t1) - std::max(ga, side.t0);
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best = &g;
    }
  }
  return best;
}

std::optional<StraightPiece> PieceFromSide(const PointCloud& cloud, const CloudScale& scale, const Face& side,
                                           const std::vector<Face>& faces, const DuctSearch& search) {
  if (side.t1 - side.t0 < 0.15 || side.z1 - side.z0 < 0.5 * search.min_side_m) return std::nullopt;
  const double tol = std::max(3.0 * scale.noise, 0.004);
  // Pipes below a duct hide the lower part of its sides from the stations:
  // the bottom may lie well below a side's lowest points.
  const double window = std::max(0.15, 5.0 * scale.spacing);
  auto bottom_z = BottomHeight(cloud, side, faces, window, search.max_side_m);
  if (!bottom_z) bottom_z = RawBottomHeight(cloud, side, window, search.max_side_m, tol);
  if (!bottom_z) return std::nullopt;
  const std::vector<Eigen::Vector2d> bottom = BottomPoints(cloud, side, *bottom_z, tol);
  if (bottom.size() < 30) return std::nullopt;
  int sign = 1;
  const double bin = std::max(0.01, 1.5 * scale.spacing);
  double width = BottomWidth(bottom, side, bin, search.max_side_m, &sign);
  // A bottom running on past any duct size, or a face much shorter than the
  // bottom beside it is wide (a duct's end cap), is not a duct's side.
  if (width < search.min_side_m || width >= search.max_side_m - bin) return std::nullopt;
  if (width > 2.0 * (side.t1 - side.t0)) return std::nullopt;
  double top = TopHeight(cloud, side, *bottom_z, search.max_side_m, tol);
  double t0 = side.t0, t1 = side.t1;
  int sides = 1;
  double rms = side.plane.rms;
  if (const Face* g = PartnerOf(side, sign, width, faces)) {
    width = std::abs(side.plane.Distance(g->plane.centroid));
    top = std::max(top, TopHeight(cloud, *g, *bottom_z, search.max_side_m, tol));
    sides = 2;
    rms = 0.5 * (rms + g->plane.rms);
  }
  const double height = CompletedHeight(width, top - *bottom_z, search);
  if (height < search.min_side_m || height > search.max_side_m) return std::nullopt;
  StraightPiece p;
  p.kind = bim::DesignKind::kDuctSegment;
  p.direction = side.axis;
  p.width_axis = side.plane.normal * sign;
  const Vector3d on_face = side.plane.centroid - side.axis * side.axis.dot(side.plane.centroid);
  p.point = on_face + p.width_axis * (0.5 * width);
  p.point.z() = *bottom_z + 0.5 * height;
  p.width = width;
  p.height = height;
  p.t0 = t0 - p.direction.dot(p.point);
  p.t1 = t1 - p.direction.dot(p.point);
  p.rms = rms;
  p.coverage = (1.0 + sides) / 3.0;
  return p;
}

// Same duct: parallel, the same centre line and section, extents not far apart.
bool SameDuct(const StraightPiece& a, const StraightPiece& b) {
  if (std::abs(a.direction.dot(b.direction)) < 0.999) return false;
  const Vector3d d = b.point - a.point;
  if ((d - d.dot(a.direction) * a.direction).norm() > 0.03) return false;
  const double tol = std::max(0.03, 0.1 * std::max(a.width, b.width));
  if (std::abs(a.width - b.width) > tol || std::abs(a.height - b.height) > tol) return false;
  const double s = a.direction.dot(b.direction) > 0 ? 1.0 : -1.0;
  const double shift = a.Param(b.point);
  const double b0 = shift + s * (s > 0 ? b.t0 : b.t1), b1 = shift + s * (s > 0 ? b.t1 : b.t0);
  return b0 < a.t1 + 1.5 && b1 > a.t0 - 1.5;
}

void Absorb(StraightPiece& a, const StraightPiece& b) {
  const double s = a.direction.dot(b.direction) > 0 ? 1.0 : -1.0;
  const double shift = a.Param(b.point);
  const double b0 = shift + s * (s > 0 ? b.t0 : b.t1), b1 = shift + s * (s > 0 ? b.t1 : b.t0);
  a.t0 = std::min(a.t0, b0);
  a.t1 = std::max(a.t1, b1);
  if (b.coverage > a.coverage) {  // the better-seen one (both sides) has the better section
    const Vector3d keep = a.point;
    a.width = b.width;
    a.height = b.height;
    a.width_axis = b.width_axis;
    a.point = b.point - (b.point - keep).dot(a.direction) * a.direction;
    a.coverage = b.coverage;
    a.rms = b.rms;
  }
}

}  // namespace

double CompletedHeight(double width, double height, const DuctSearch& search) {
  double best = height;
  for (const Eigen::Vector2d& s : search.sections) {
    if (std::abs(s.x() - width) > 0.1 * s.x() || s.y() < height + 0.03) continue;
    if (best == height || s.y() < best) best = s.y();
  }
  return best;
}

std::vector<StraightPiece> DetectDuctPieces(const PointCloud& instance, const CloudScale& scale,
                                            const std::vector<std::vector<uint32_t>>& regions,
                                            const DuctSearch& search) {
  const std::vector<Face> faces = PlanarFaces(instance, scale, regions);
  std::vector<StraightPiece> raw;
  for (const Face& f : faces) {
    if (f.horizontal) continue;
    if (auto p = PieceFromSide(instance, scale, f, faces, search)) raw.push_back(*p);
  }
  // Ducts whose sides the stations hardly see: from their bottom alone.
  for (StraightPiece& p : DuctsFromBottoms(instance, scale, regions, raw, search)) raw.push_back(std::move(p));
  std::vector<StraightPiece> merged;
  for (const StraightPiece& p : raw) {
    bool absorbed = false;
    for (StraightPiece& m : merged) {
      if (SameDuct(m, p)) {
        Absorb(m, p);
        absorbed = true;
        break;
      }
    }
    if (!absorbed) merged.push_back(p);
  }
  return merged;
}

}  // namespace asbuilt::bim_scan
