#include "core/fitting/tee_branch.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/fitting/axis_frame.h"

namespace asbuilt {
namespace {

using fitting_detail::AxisFrame;
using fitting_detail::NearAxis;

struct Foreign {
  Eigen::Vector3d q;  // axis frame: x, y across, z = t
  Eigen::Vector3d n;  // unit normal, axis frame
};

// Circle (centre, radius) through 2D points: Kasa's algebraic fit, then
// Gauss-Newton on the geometric distances with a Cauchy loss at `scale`.
bool FitCircle(const std::vector<Eigen::Vector2d>& p, double scale, Eigen::Vector2d& centre, double& radius) {
  if (p.size() < 6) return false;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& x : p) {
    const Eigen::Vector3d row(x.x(), x.y(), 1.0);
    a += row * row.transpose();
    b += row * x.squaredNorm();
  }
  const Eigen::Vector3d sol = a.ldlt().solve(b);
  centre = 0.5 * sol.head<2>();
  const double r2 = sol.z() + centre.squaredNorm();
  if (!(r2 > 0.0)) return false;
  radius = std::sqrt(r2);
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const auto& x : p) {
      const Eigen::Vector2d d = x - centre;
      const double n = d.norm();
      if (!(n > 1e-12)) continue;
      const double res = n - radius;
      const double w = 1.0 / (1.0 + (res / scale) * (res / scale));
      const Eigen::Vector3d j(-d.x() / n, -d.y() / n, -1.0);
      jtj += w * j * j.transpose();
      jtr += w * j * res;
    }
    const Eigen::Vector3d step = -jtj.ldlt().solve(jtr);
    if (!step.allFinite()) return false;
    centre += step.head<2>();
    radius += step.z();
    if (step.norm() < 1e-7) break;
  }
  return std::isfinite(radius) && radius > 0.0;
}

double Median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// One cluster of foreign points: a branch, or nothing.
std::optional<TeeBranch> BranchOf(const std::vector<Foreign>& pts, const AxisFrame& f, const CloudScale& scale) {
  const double r = f.c.radius;
  if (pts.size() < 30) return std::nullopt;
  // The Gauss map's smallest eigenvector, again over the points whose
  // normals are within 20 deg of perpendicular to it: outliers and other
  // surfaces in the cluster leave, the branch's own normals stay.
  auto gauss_axis = [](const std::vector<Foreign>& set) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const Foreign& p : set) m += p.n * p.n.transpose();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m);
  };
  const Eigen::Vector3d first = gauss_axis(pts).eigenvectors().col(0);
  std::vector<Foreign> kept;
  for (const Foreign& p : pts)
    if (std::abs(p.n.dot(first)) < 0.34) kept.push_back(p);
  if (kept.size() < 0.6 * static_cast<double>(pts.size()) || kept.size() < 30) return std::nullopt;
  const auto eig = gauss_axis(kept);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (!(ev(0) < 0.03 * ev.sum())) return std::nullopt;  // normals not all perpendicular to one direction
  Eigen::Vector3d b = eig.eigenvectors().col(0);
  if (std::abs(b.z()) > 0.2) return std::nullopt;  // b must be across the run
  b.z() = 0.0;
  b.normalize();
  const Eigen::Vector3d w = Eigen::Vector3d::UnitZ().cross(b);
  // The branch leaves on one side.
  size_t plus = 0;
  for (const Foreign& p : kept) plus += p.q.dot(b) > 0.0 ? 1 : 0;
  const size_t side = std::max(plus, kept.size() - plus);
  if (side < 0.9 * static_cast<double>(kept.size())) return std::nullopt;
  if (plus < kept.size() - plus) b = -b;
  std::vector<Eigen::Vector2d> section;
  for (const Foreign& p : kept) section.emplace_back(p.q.z(), p.q.dot(w));
  Eigen::Vector2d centre;
  double radius = 0.0;
  if (!FitCircle(section, std::max(2.0 * scale.noise, 0.001), centre, radius)) return std::nullopt;
  if (radius < 0.4 * r || radius > 1.1 * r) return std::nullopt;
  if (std::abs(centre.y()) > std::max(0.25 * r, 0.02)) return std::nullopt;  // its axis passes beside the run's
  std::vector<double> res;
  for (const auto& x : section) res.push_back(std::abs((x - centre).norm() - radius));
  const double rms = 1.4826 * Median(res);
  if (rms > std::max(3.0 * scale.noise, 0.1 * radius)) return std::nullopt;
  TeeBranch out;
  out.t = centre.x();
  out.radius = radius;
  out.direction = (b.x() * f.u + b.y() * f.v).normalized();
  out.points = kept.size();
  out.rms = rms;
  return out;
}

}  // namespace

std::vector<TeeBranch> FindTeeBranches(const PointCloud& cloud, const KdTree& tree, const CloudScale& scale,
                                       const Cylinder& run, double t0, double t1) {
  if (!cloud.has_normals() || !(t1 > t0)) return {};
  const AxisFrame f(run);
  const double r = f.c.radius;
  const double lo = r + std::max(4.0 * scale.noise, 0.006), hi = r + std::max(1.5 * r, 0.06);
  const double bin = std::max(2.0 * scale.spacing, 0.01);
  const long bins = static_cast<long>(std::ceil((t1 - t0) / bin)) + 1;
  std::vector<std::vector<Foreign>> by_bin(static_cast<size_t>(bins));
  const Eigen::Matrix3d to_frame = (Eigen::Matrix3d() << f.u.transpose(), f.v.transpose(), f.c.direction.transpose()).finished();
  NearAxis(cloud, tree, f, t0, t1, hi, [&](uint32_t i, const Eigen::Vector3d& q) {
    if (std::hypot(q.x(), q.y()) <= lo) return;
    const Eigen::Vector3d n = cloud.normals()[i].cast<double>();
    if (!n.allFinite() || !(n.norm() > 0.0)) return;
    const auto k = static_cast<size_t>(std::clamp<long>(std::lround((q.z() - t0) / bin), 0, bins - 1));
    by_bin[k].push_back({q, to_frame * n.normalized()});
  });
  // Clusters: runs of bins well above the background (outliers, a wall or
  // a pipe beside the run give a few points in every bin; one bin below is
  // tolerated), about a branch diameter long.
  std::vector<double> counts;
  for (const auto& v : by_bin) counts.push_back(static_cast<double>(v.size()));
  std::nth_element(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2), counts.end());
  const size_t dense = static_cast<size_t>(std::max(3.0, 2.0 * counts[counts.size() / 2] + 3.0));
  auto busy = [&](long k) { return by_bin[static_cast<size_t>(k)].size() >= dense; };
  std::vector<TeeBranch> out;
  long b = 0;
  while (b < bins) {
    if (!busy(b)) {
      ++b;
      continue;
    }
    long e = b;
    while (e + 1 < bins && (busy(e + 1) || (e + 2 < bins && busy(e + 2)))) ++e;
    const double length = static_cast<double>(e - b + 1) * bin;
    if (length >= 0.6 * r && length <= 3.0 * r + 2.0 * bin) {
      std::vector<Foreign> cluster;
      for (long k = b; k <= e; ++k)
        cluster.insert(cluster.end(), by_bin[static_cast<size_t>(k)].begin(), by_bin[static_cast<size_t>(k)].end());
      if (auto branch = BranchOf(cluster, f, scale)) out.push_back(*branch);
    }
    b = e + 1;
  }
  return out;
}

}  // namespace asbuilt
