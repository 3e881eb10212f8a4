#include "core/bim_scan/duct_bottoms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/bim_scan/point_labels.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt::bim_scan {

namespace {

using Eigen::Vector3d;

constexpr int kSlices = 5;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Strip {
  Vector3d axis, across;
  double t0 = 0.0, t1 = 0.0;   // along axis
  double c = 0.0, width = 0.0; // across: centre and width
  double z = 0.0, rms = 0.0;
};

// A straight strip: every slice along the long axis of one width and centre.
std::optional<Strip> StripOf(const PointCloud& cloud, const std::vector<uint32_t>& region, const DuctSearch& search) {
  auto fit = FitPlaneLeastSquares(cloud.positions(), region);
  if (!fit.ok() || std::abs(fit->normal.z()) < 0.97) return std::nullopt;
  Strip s;
  s.axis = Vector3d(fit->axis1.x(), fit->axis1.y(), 0.0).normalized();
  s.across = Vector3d::UnitZ().cross(s.axis);
  s.z = fit->centroid.z();
  s.rms = fit->rms;
  std::vector<double> t;
  t.reserve(region.size());
  for (const uint32_t i : region) t.push_back(s.axis.dot(cloud.positions()[i].cast<double>()));
  s.t0 = Quantile(t, 0.005);
  s.t1 = Quantile(t, 0.995);
  std::array<std::vector<double>, kSlices> slices;
  for (size_t k = 0; k < region.size(); ++k) {
    const int slice = std::clamp(static_cast<int>((t[k] - s.t0) / (s.t1 - s.t0) * kSlices), 0, kSlices - 1);
    slices[static_cast<size_t>(slice)].push_back(s.across.dot(cloud.positions()[region[k]].cast<double>()));
  }
  std::vector<double> widths, centres;
  for (const auto& c : slices) {
    if (c.size() < 10) return std::nullopt;  // a gap: not one strip
    const double lo = Quantile(c, 0.01), hi = Quantile(c, 0.99);
    widths.push_back(hi - lo);
    centres.push_back(0.5 * (lo + hi));
  }
  s.width = Quantile(widths, 0.5);
  s.c = Quantile(centres, 0.5);
  if (s.width < search.min_side_m || s.width > search.max_side_m) return std::nullopt;
  if (s.t1 - s.t0 < std::max(0.5, 1.5 * s.width)) return std::nullopt;
  for (int k = 0; k < kSlices; ++k) {
    if (std::abs(widths[static_cast<size_t>(k)] - s.width) > 0.15 * s.width + 0.01) return std::nullopt;
    if (std::abs(centres[static_cast<size_t>(k)] - s.c) > 0.05 * s.width + 0.01) return std::nullopt;
  }
  return s;
}

// The highest points on the vertical planes through the strip's edges,
// within its extent: 99.5 % per slice along it, the median over the slices
// (a hanger on a side lifts one slice); the number of side points in `count`.
double SideTop(const PointCloud& cloud, const Strip& s, double max_side, double tol, size_t* count) {
  std::array<std::vector<double>, kSlices> z;
  *count = 0;
  for (const Eigen::Vector3f& q : cloud.positions()) {
    const Vector3d p = q.cast<double>();
    if (p.z() < s.z + tol || p.z() > s.z + max_side) continue;
    const double t = s.axis.dot(p);
    if (t < s.t0 || t > s.t1) continue;
    if (std::abs(std::abs(s.across.dot(p) - s.c) - 0.5 * s.width) > tol) continue;
    const int k = std::clamp(static_cast<int>((t - s.t0) / (s.t1 - s.t0) * kSlices), 0, kSlices - 1);
    z[static_cast<size_t>(k)].push_back(p.z());
    ++*count;
  }
  std::vector<double> tops;
  for (const auto& slice : z) {
    if (slice.size() >= 3) tops.push_back(Quantile(slice, 0.995));
  }
  return tops.empty() ? s.z : Quantile(tops, 0.5);
}

// The region's points no found piece has: a side-based piece may cover one
// leg of an L-shaped bottom, or one stretch of a long one.
std::vector<uint32_t> Uncovered(const PointCloud& cloud, const std::vector<uint32_t>& region,
                                const std::vector<StraightPiece>& found, double tol) {
  std::vector<uint32_t> out;
  for (const uint32_t i : region) {
    const Vector3d p = cloud.positions()[i].cast<double>();
    if (std::none_of(found.begin(), found.end(), [&](const StraightPiece& f) { return OnPieceSurface(f, p, tol); })) {
      out.push_back(i);
    }
  }
  return out;
}

}  // namespace

std::vector<StraightPiece> DuctsFromBottoms(const PointCloud& cloud, const CloudScale& scale,
                                            const std::vector<std::vector<uint32_t>>& regions,
                                            const std::vector<StraightPiece>& found, const DuctSearch& search) {
  const double tol = std::max(3.0 * scale.noise, 0.006);
  std::vector<StraightPiece> out;
  for (const auto& region : regions) {
    if (region.size() < 200) continue;
    const std::vector<uint32_t> open = Uncovered(cloud, region, found, tol);
    if (open.size() < 200) continue;
    const auto strip = StripOf(cloud, open, search);
    if (!strip) continue;
    size_t side_points = 0;
    const double top = SideTop(cloud, *strip, search.max_side_m, tol, &side_points);
    const double height = CompletedHeight(strip->width, top - strip->z, search);
    if (side_points < 10 || height < search.min_side_m) continue;
    StraightPiece p;
    p.kind = bim::DesignKind::kDuctSegment;
    p.direction = strip->axis;
    p.width_axis = strip->across;
    p.width = strip->width;
    p.height = height;
    p.point = strip->c * strip->across + Vector3d(0, 0, strip->z + 0.5 * height);
    p.t0 = strip->t0;
    p.t1 = strip->t1;
    p.rms = strip->rms;
    p.coverage = 1.0 / 3.0;
    out.push_back(p);
  }
  return out;
}

}  // namespace asbuilt::bim_scan
