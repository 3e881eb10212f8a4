#include "core/bim_scan/structure_points.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::bim_scan {

namespace {

constexpr double kWindow = 0.05;   // m: points this close to a face measure its band
constexpr double kMinBand = 0.01;  // m
constexpr double kMaxBand = 0.05;  // m

double Median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct LocalBox {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;
  Eigen::Vector3d half;
  Eigen::AlignedBox3d bounds;  // axis-aligned, grown by the window
};

LocalBox ToLocal(const bim::StructuralElement& e, const Eigen::Vector3d& origin) {
  LocalBox b{e.centre - origin, e.axes, e.half_extents.cwiseAbs(), {}};
  const Eigen::Vector3d reach = (e.axes.cwiseAbs() * b.half).array() + kWindow;
  b.bounds = Eigen::AlignedBox3d(b.centre - reach, b.centre + reach);
  return b;
}

// Signed distances of the points within the coarse window of the box.
std::vector<double> WindowDistances(const PointCloud& scan, const LocalBox& box, std::vector<uint32_t>& near) {
  std::vector<double> d;
  near.clear();
  const auto& pos = scan.positions();
  for (uint32_t i = 0; i < pos.size(); ++i) {
    const Eigen::Vector3d p = pos[i].cast<double>();
    if (!p.allFinite() || !box.bounds.contains(p)) continue;
    const double s = BoxSignedDistance(p, box.centre, box.axes, box.half);
    if (s > kWindow) continue;
    d.push_back(s);
    near.push_back(i);
  }
  return d;
}

// |median| + 4 robust sigma of the face distances (inside points included:
// they are the far side of the noise band).
double BandFrom(std::vector<double> d) {
  if (d.size() < 20) return kMinBand;
  const double median = Median(d);
  std::vector<double> dev(d.size());
  for (size_t i = 0; i < d.size(); ++i) dev[i] = std::abs(d[i] - median);
  const double sigma = 1.4826 * Median(dev);
  return std::clamp(std::abs(median) + 4.0 * sigma, kMinBand, kMaxBand);
}

}  // namespace

double BoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& half_extents) {
  const Eigen::Vector3d q = (axes.transpose() * (p - centre)).cwiseAbs() - half_extents;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

Result<StructureBands> MarkStructurePoints(const PointCloud& scan, const std::vector<bim::StructuralElement>& elements,
                                           const Progress& progress) {
  StructureBands out;
  out.on_structure.assign(scan.size(), 0);
  std::vector<uint32_t> near;
  for (size_t e = 0; e < elements.size(); ++e) {
    if (!progress.Update("structure", static_cast<double>(e) / static_cast<double>(elements.size()))) {
      return MakeError(ErrorCode::kCancelled, "mep extraction: cancelled while marking structure");
    }
    const LocalBox box = ToLocal(elements[e], scan.origin());
    std::vector<double> d = WindowDistances(scan, box, near);
    const double band = BandFrom(d);
    out.band_m.push_back(band);
    for (size_t k = 0; k < near.size(); ++k) {
      if (d[k] <= band && !out.on_structure[near[k]]) {
        out.on_structure[near[k]] = 1;
        ++out.points;
      }
    }
  }
  return out;
}

}  // namespace asbuilt::bim_scan
