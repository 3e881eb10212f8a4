#include "core/segmentation/dual_seed_extraction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

namespace asbuilt {

namespace {

constexpr double kDefaultEps = 0.1;
constexpr size_t kDefaultMinPoints = 10;
constexpr double kDenseSpacing = 0.01;          // the spacing the default cluster size is meant for
constexpr uint64_t kDenseMinClusterSize = 10000;
constexpr uint64_t kMinScaledClusterSize = 50;
constexpr size_t kMinGroundPoints = 10;
constexpr double kMaxGroundTiltCos = 0.5;       // planes steeper than 60 degrees are no ground
constexpr double kBelowCheckRadiusFactor = 3.0; // the nothing-below test looks this far around the seed

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string FmtPoint(const Eigen::Vector3d& p) {
  std::string s = "(";  // appended, not "(" + ...: GCC 12 -O3 warns -Wrestrict on that
  s += Fmt(p.x());
  s += ", ";
  s += Fmt(p.y());
  s += ", ";
  s += Fmt(p.z());
  s += ")";
  return s;
}

std::vector<uint32_t> PointsWithin(const PointCloud& cloud, const Eigen::Vector3f& centre, float radius) {
  std::vector<uint32_t> out;
  const float r_sq = radius * radius;
  const auto& p = cloud.positions();
  for (size_t i = 0; i < p.size(); ++i) {
    if ((p[i] - centre).squaredNorm() <= r_sq) out.push_back(static_cast<uint32_t>(i));
  }
  return out;
}

// The RANSAC ground plane around the seed, normal up.
Result<PlaneFit> FitGroundPlane(const PointCloud& cloud, const Eigen::Vector3d& seed_global,
                                const GroundRemovalOptions& o, size_t& disc_points) {
  const Eigen::Vector3f seed = cloud.LocalFromGlobal(seed_global);
  const auto disc = PointsWithin(cloud, seed, static_cast<float>(o.seed_radius));
  disc_points = disc.size();
  if (disc.size() < kMinGroundPoints) {
    return MakeError(ErrorCode::kInvalidData, "ground seed " + FmtPoint(seed_global) + ": only " +
                                                  std::to_string(disc.size()) + " points within " +
                                                  Fmt(o.seed_radius) + " m (need " +
                                                  std::to_string(kMinGroundPoints) + ")");
  }
  PlaneRansacOptions ransac;
  ransac.threshold = o.ransac_threshold;
  auto fit = FitPlaneRansac(cloud.positions(), disc, ransac);
  if (!fit.ok()) {
    return MakeError(ErrorCode::kInvalidData, "ground seed " + FmtPoint(seed_global) + ": " + fit.error().message);
  }
  PlaneFit plane = fit->plane;
  if (plane.normal.z() < 0) plane = plane.Flipped();
  if (plane.normal.z() < kMaxGroundTiltCos) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "ground seed " + FmtPoint(seed_global) + ": the plane around it is " +
                         Fmt(std::acos(plane.normal.z()) * 180.0 / std::numbers::pi) +
                         " degrees from level: the seed is not on the ground (on a component's side?)");
  }
  return plane;
}

// Nothing of the site lies well below the ground: points there mean the
// seed's plane is a component's top, not the ground.
Status CheckNothingBelow(const PointCloud& cloud, const PlaneFit& ground, const Eigen::Vector3d& seed_global,
                         const GroundRemovalOptions& o) {
  const Eigen::Vector3d seed = (seed_global - cloud.origin());
  const double radius = kBelowCheckRadiusFactor * o.seed_radius;
  const double depth = std::max(3.0 * o.band, 0.15);
  size_t around = 0, below = 0;
  for (const auto& pf : cloud.positions()) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double h = ground.Distance(p);
    const Eigen::Vector3d in_plane = (p - seed) - ((p - seed).dot(ground.normal)) * ground.normal;
    if (in_plane.squaredNorm() > radius * radius) continue;
    ++around;
    below += h < -depth;
  }
  if (below > std::max<size_t>(20, around / 50)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "ground seed " + FmtPoint(seed_global) + ": " + std::to_string(below) + " points lie more than " +
                         Fmt(depth) + " m below the plane fitted around it (within " + Fmt(radius) +
                         " m): the seed is not on the ground (on a component?)");
  }
  return Status::Ok();
}

DbscanOptions ScaledDbscan(const DualSeedOptions& o, double spacing) {
  DbscanOptions d = o.component;
  d.threads = o.threads;
  if (d.eps <= 0.0) d.eps = std::max(kDefaultEps, 3.0 * spacing);
  if (d.min_points == 0) d.min_points = kDefaultMinPoints;
  if (d.min_cluster_size == 0) {
    const double scale = spacing > kDenseSpacing ? (kDenseSpacing / spacing) * (kDenseSpacing / spacing) : 1.0;
    d.min_cluster_size = std::max<uint64_t>(kMinScaledClusterSize,
                                            static_cast<uint64_t>(std::llround(kDenseMinClusterSize * scale)));
  }
  return d;
}

// The cluster of the component seed: that of the nearest clustered point
// within 3 eps (a click lands on the surface, not on a point).
Result<int32_t> SeedCluster(const std::vector<Eigen::Vector3f>& points, const std::vector<int32_t>& labels,
                            const Eigen::Vector3f& seed, double eps, const Eigen::Vector3d& seed_global) {
  const float reach_sq = static_cast<float>(9.0 * eps * eps);
  float best = std::numeric_limits<float>::infinity(), best_clustered = best;
  int32_t label = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - seed).squaredNorm();
    best = std::min(best, d);
    if (labels[i] >= 0 && d < best_clustered) {
      best_clustered = d;
      label = labels[i];
    }
  }
  if (!(best <= reach_sq)) {
    return MakeError(ErrorCode::kInvalidArgument, "component seed " + FmtPoint(seed_global) +
                                                      ": no point above the ground within " + Fmt(3.0 * eps) + " m");
  }
  if (label < 0 || !(best_clustered <= reach_sq)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "component seed " + FmtPoint(seed_global) +
                         ": its points are in no cluster of at least the minimum cluster size (noise or clutter)");
  }
  return label;
}

}  // namespace

Status ValidateDualSeedOptions(const DualSeedOptions& o) {
  const auto& g = o.ground;
  if (!(g.seed_radius > 0.0 && g.seed_radius <= 100.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "ground.seed_radius must be in (0, 100] m");
  }
  if (!(g.band > 0.0 && g.band <= 10.0)) return MakeError(ErrorCode::kInvalidArgument, "ground.band must be in (0, 10] m");
  if (!(g.ransac_threshold > 0.0 && g.ransac_threshold <= 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "ground.ransac_threshold must be in (0, 1] m");
  }
  DbscanOptions probe = ScaledDbscan(o, kDenseSpacing);
  if (Status s = ValidateDbscanOptions(probe); !s.ok()) return MakeError(ErrorCode::kInvalidArgument, "component " + s.error().message);
  return Status::Ok();
}

Result<DualSeedResult> ExtractComponent(const PointCloud& cloud, const Eigen::Vector3d& ground_seed,
                                        const Eigen::Vector3d& component_seed, const DualSeedOptions& options,
                                        const Progress& progress) {
  if (Status s = ValidateDualSeedOptions(options); !s.ok()) return s.error();
  if (!ground_seed.allFinite() || !component_seed.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "dual seeds: a seed is not finite");
  }
  if (Status s = cloud.Validate(); !s.ok()) return s.error();
  DualSeedResult result;
  size_t disc_points = 0;
  auto ground = FitGroundPlane(cloud, ground_seed, options.ground, disc_points);
  if (!ground.ok()) return ground.error();
  result.ground = *ground;
  if (Status s = CheckNothingBelow(cloud, result.ground, ground_seed, options.ground); !s.ok()) return s.error();
  const double seed_height = result.ground.Distance(component_seed - cloud.origin());
  if (seed_height <= options.ground.band) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "component seed " + FmtPoint(component_seed) + " is " + Fmt(seed_height) +
                         " m from the ground plane (within the +-" + Fmt(options.ground.band) +
                         " m band or below): it is on the ground, not on a component");
  }
  const double disc_area = std::numbers::pi * options.ground.seed_radius * options.ground.seed_radius;
  result.spacing = std::sqrt(disc_area / static_cast<double>(disc_points));
  result.dbscan = ScaledDbscan(options, result.spacing);
  if (!progress.Update("ground removal", 0.0)) return MakeError(ErrorCode::kCancelled, "dual seeds: cancelled");

  std::vector<Eigen::Vector3f> above;
  std::vector<uint32_t> index_of;
  above.reserve(cloud.size());
  index_of.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.positions()[i];
    if (std::abs(result.ground.Distance(p.cast<double>())) <= options.ground.band) continue;
    above.push_back(p);
    index_of.push_back(static_cast<uint32_t>(i));
  }
  result.ground_points = cloud.size() - above.size();
  auto clusters = ClusterDbscan(above, result.dbscan, progress.Sub(0.05, 0.95));
  if (!clusters.ok()) return clusters.error();
  result.clusters = clusters->cluster_sizes.size();
  auto label = SeedCluster(above, clusters->labels, cloud.LocalFromGlobal(component_seed), result.dbscan.eps,
                           component_seed);
  if (!label.ok()) return label.error();
  for (size_t i = 0; i < above.size(); ++i) {
    if (clusters->labels[i] == *label) result.component.push_back(index_of[i]);
  }
  progress.Update("dual seeds", 1.0);
  return result;
}

}  // namespace asbuilt
