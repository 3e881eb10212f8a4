#include "core/bim_scan/sparse_pipes.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/fitting/auto_primitives.h"
#include "core/fitting/cylinder_refine.h"
#include "core/fitting/section_circle.h"
#include "core/segmentation/dbscan.h"

namespace asbuilt::bim_scan {

namespace {

using Eigen::Vector3d;

constexpr size_t kMinPoints = 30;
constexpr double kMinLength = 0.3;   // m
constexpr double kMinArcDeg = 45.0;
constexpr int kLineTrials = 200;
constexpr int kPipesPerCluster = 6;

std::vector<std::vector<uint32_t>> Clusters(const PointCloud& cloud, std::span<const uint32_t> points, double eps) {
  std::vector<Eigen::Vector3f> pos;
  pos.reserve(points.size());
  for (const uint32_t i : points) pos.push_back(cloud.positions()[i]);
  DbscanOptions o;
  o.eps = eps;
  o.min_points = 4;
  o.min_cluster_size = kMinPoints;
  o.threads = 1;
  auto db = ClusterDbscan(pos, o);
  std::vector<std::vector<uint32_t>> out;
  if (!db.ok()) return out;
  out.resize(db->cluster_sizes.size());
  for (size_t k = 0; k < points.size(); ++k) {
    if (db->labels[k] >= 0) out[static_cast<size_t>(db->labels[k])].push_back(points[k]);
  }
  return out;
}

double LineDistance(const Vector3d& p, const Vector3d& a, const Vector3d& d) {
  const Vector3d v = p - a;
  return (v - v.dot(d) * d).norm();
}

// The points of the best RANSAC line's band, and its direction.
std::vector<uint32_t> BestLineBand(const PointCloud& cloud, const std::vector<uint32_t>& pts, double band,
                                   SampleRng& rng, Vector3d* direction) {
  std::vector<uint32_t> best;
  const auto n = static_cast<uint32_t>(pts.size());
  for (int trial = 0; trial < kLineTrials; ++trial) {
    const Vector3d a = cloud.positions()[pts[rng.Below(n)]].cast<double>();
    const Vector3d b = cloud.positions()[pts[rng.Below(n)]].cast<double>();
    if ((b - a).norm() < 0.2) continue;
    const Vector3d d = (b - a).normalized();
    std::vector<uint32_t> in;
    for (const uint32_t i : pts) {
      if (LineDistance(cloud.positions()[i].cast<double>(), a, d) <= band) in.push_back(i);
    }
    if (in.size() > best.size()) {
      best = std::move(in);
      *direction = d;
    }
  }
  return best;
}

std::optional<Cylinder> StartCylinder(const PointCloud& cloud, const std::vector<uint32_t>& band,
                                      const Vector3d& direction) {
  Vector3d centroid = Vector3d::Zero();
  for (const uint32_t i : band) centroid += cloud.positions()[i].cast<double>();
  centroid /= static_cast<double>(band.size());
  const SectionFrame frame = SectionFrame::Make(centroid, direction);
  const std::vector<Eigen::Vector2d> section = ProjectToSection(cloud.positions(), band, frame);
  auto circle = FitCircleAlgebraic(section);
  if (!circle.ok()) return std::nullopt;
  return Cylinder{frame.Lift(circle->centre), direction, circle->radius};
}

std::optional<StraightPiece> PipeFrom(const PointCloud& cloud, const std::vector<uint32_t>& band,
                                      const Vector3d& direction, const CloudScale& scale, const PipeSearch& search) {
  const auto start = StartCylinder(cloud, band, direction);
  if (!start || !(start->radius > 0.5 * search.min_radius_m) || start->radius > 2.0 * search.max_radius_m) {
    return std::nullopt;
  }
  CylinderRefineOptions o;
  o.inlier_distance_m = std::max(3.0 * scale.noise, 0.003);
  o.min_inliers = kMinPoints;
  auto fit = RefineCylinder(cloud, band, *start, o);
  if (!fit.ok()) return std::nullopt;
  const Cylinder& c = fit->cylinder;
  if (c.radius < search.min_radius_m || c.radius > search.max_radius_m || fit->arc_deg < kMinArcDeg) return std::nullopt;
  if (fit->rms_m > std::max(2.0 * scale.noise, 0.002)) return std::nullopt;
  double t0 = 1e300, t1 = -1e300;
  for (const uint32_t i : fit->inliers) {
    const double t = AxisParameter(c, cloud.positions()[i].cast<double>());
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  if (t1 - t0 < kMinLength) return std::nullopt;
  StraightPiece p;
  p.point = c.point;
  p.direction = c.direction.normalized();
  p.radius = c.radius;
  p.t0 = t0;
  p.t1 = t1;
  p.rms = fit->rms_m;
  p.inliers = static_cast<int64_t>(fit->inliers.size());
  p.coverage = std::clamp(fit->arc_deg / 180.0, 0.0, 1.0);
  return p;
}

}  // namespace

std::vector<StraightPiece> SparsePipePieces(const PointCloud& cloud, std::span<const uint32_t> leftover,
                                            const CloudScale& scale, const PipeSearch& search, uint64_t seed) {
  std::vector<StraightPiece> pieces;
  if (leftover.size() < kMinPoints) return pieces;
  const double band = std::min(1.5 * search.max_radius_m, 0.15);
  const double tol = std::max(3.0 * scale.noise, 0.004);
  uint64_t stream = 0;
  for (std::vector<uint32_t>& cluster : Clusters(cloud, leftover, std::max(0.03, 3.0 * scale.spacing))) {
    SampleRng rng(seed, stream++);
    for (int k = 0; k < kPipesPerCluster && cluster.size() >= kMinPoints; ++k) {
      Vector3d direction = Vector3d::UnitX();
      const std::vector<uint32_t> line = BestLineBand(cloud, cluster, band, rng, &direction);
      if (line.size() < kMinPoints) break;
      const auto piece = PipeFrom(cloud, line, direction, scale, search);
      if (!piece) break;
      pieces.push_back(*piece);
      std::erase_if(cluster, [&](uint32_t i) {
        const Vector3d p = cloud.positions()[i].cast<double>();
        const double t = piece->Param(p);
        return t >= piece->t0 - tol && t <= piece->t1 + tol &&
               std::abs(LineDistance(p, piece->point, piece->direction) - piece->radius) <= tol;
      });
    }
  }
  return pieces;
}

}  // namespace asbuilt::bim_scan
