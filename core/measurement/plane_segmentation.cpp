#include "core/measurement/plane_segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <set>
#include <string>

#include "core/common/parallel_for.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/surface_preparation.h"

namespace asbuilt {

namespace {

constexpr double kMinDistanceThreshold = 0.001;
constexpr double kMergeGapSpacings = 10.0;
constexpr double kMinMergeGap = 0.1;
constexpr double kSupportSpacings = 6.0;

struct Fitted {
  std::vector<uint32_t> points;
  PlaneFit plane;
  size_t regions = 1;
};

// RANSAC on the points, then only the inliers are kept (a region that
// crept over an edge loses the other face's points).
std::optional<Fitted> FitRegion(const std::vector<Eigen::Vector3f>& positions, const std::vector<uint32_t>& points,
                                double threshold) {
  PlaneRansacOptions ransac;
  ransac.threshold = threshold;
  auto fit = FitPlaneRansac(positions, points, ransac);
  if (!fit.ok()) return std::nullopt;
  return Fitted{std::move(fit->inliers), fit->plane, 1};
}

bool Coplanar(const PlaneFit& a, const PlaneFit& b, double cos_angle, double distance) {
  return std::abs(a.normal.dot(b.normal)) >= cos_angle && std::abs(a.Distance(b.centroid)) <= distance &&
         std::abs(b.Distance(a.centroid)) <= distance;
}

// Pairs of regions with points closer than `gap` (every other point is
// enough to find a gap several spacings wide).
std::set<std::pair<int32_t, int32_t>> TouchingPairs(const KdTree& tree, const std::vector<int32_t>& label, double gap,
                                                    int threads) {
  const size_t n = label.size();
  std::vector<std::set<std::pair<int32_t, int32_t>>> per_thread(static_cast<size_t>(ResolveThreadCount(threads)));
  ParallelFor(n, 4096, threads, [&](size_t begin, size_t end, int thread) {
    std::vector<uint32_t> idx;
    std::vector<float> dist;
    auto& pairs = per_thread[static_cast<size_t>(thread)];
    for (size_t i = begin; i < end; i += 2) {
      if (label[i] < 0) continue;
      tree.Radius(tree.points()[i], static_cast<float>(gap), idx, dist);
      for (uint32_t j : idx) {
        if (label[j] > label[i]) pairs.emplace(label[i], label[j]);
      }
    }
  });
  std::set<std::pair<int32_t, int32_t>> all;
  for (auto& s : per_thread) all.insert(s.begin(), s.end());
  return all;
}

int32_t FindRoot(std::vector<int32_t>& parent, int32_t x) {
  while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
  return x;
}

// Merges touching coplanar regions and refits each merged set.
std::vector<Fitted> MergeCoplanar(const std::vector<Eigen::Vector3f>& positions, const KdTree& tree,
                                  std::vector<Fitted> regions, const PlaneSegmentationOptions& o, double gap,
                                  double threshold, size_t& merged) {
  std::vector<int32_t> label(positions.size(), -1);
  for (size_t r = 0; r < regions.size(); ++r) {
    for (uint32_t p : regions[r].points) label[p] = static_cast<int32_t>(r);
  }
  std::vector<int32_t> parent(regions.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double cos_angle = std::cos(o.coplanar_angle_deg * std::numbers::pi / 180.0);
  for (const auto& [a, b] : TouchingPairs(tree, label, gap, o.threads)) {
    if (!Coplanar(regions[static_cast<size_t>(a)].plane, regions[static_cast<size_t>(b)].plane, cos_angle,
                  o.coplanar_distance)) {
      continue;
    }
    const int32_t ra = FindRoot(parent, a), rb = FindRoot(parent, b);
    if (ra != rb) parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::map<int32_t, std::vector<size_t>> groups;
  for (size_t r = 0; r < regions.size(); ++r) groups[FindRoot(parent, static_cast<int32_t>(r))].push_back(r);
  std::vector<Fitted> out;
  for (auto& [root, members] : groups) {
    if (members.size() == 1) {
      out.push_back(std::move(regions[members[0]]));
      continue;
    }
    merged += members.size() - 1;
    std::vector<uint32_t> points;
    for (size_t m : members) points.insert(points.end(), regions[m].points.begin(), regions[m].points.end());
    std::sort(points.begin(), points.end());
    if (auto fit = FitRegion(positions, points, threshold)) {
      fit->regions = members.size();
      out.push_back(std::move(*fit));
    }
  }
  return out;
}

// Points near a plane's points (within radius) and on it (within
// threshold) join its support; a border point may support two planes.
void AddSupport(const KdTree& tree, std::vector<SegmentedPlane>& planes, const std::vector<int32_t>& labels,
                double radius, double threshold, int threads) {
  const size_t n = labels.size();
  std::vector<std::vector<std::pair<int32_t, uint32_t>>> found(static_cast<size_t>(ResolveThreadCount(threads)));
  ParallelFor(n, 4096, threads, [&](size_t begin, size_t end, int thread) {
    std::vector<uint32_t> idx;
    std::vector<float> dist;
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d p = tree.points()[i].cast<double>();
      tree.Radius(tree.points()[i], static_cast<float>(radius), idx, dist);
      std::set<int32_t> near;
      for (uint32_t j : idx) {
        if (labels[j] >= 0 && labels[j] != labels[i]) near.insert(labels[j]);
      }
      for (int32_t plane : near) {
        if (std::abs(planes[static_cast<size_t>(plane)].plane.Distance(p)) <= threshold) {
          found[static_cast<size_t>(thread)].emplace_back(plane, static_cast<uint32_t>(i));
        }
      }
    }
  });
  for (auto& plane : planes) plane.support = plane.points;
  for (const auto& list : found) {
    for (const auto& [plane, point] : list) planes[static_cast<size_t>(plane)].support.push_back(point);
  }
  for (auto& plane : planes) {
    std::sort(plane.support.begin(), plane.support.end());
    plane.support.erase(std::unique(plane.support.begin(), plane.support.end()), plane.support.end());
  }
}

}  // namespace

Status ValidatePlaneSegmentationOptions(const PlaneSegmentationOptions& o) {
  if (Status s = ValidateRegionGrowingOptions(o.regions); !s.ok()) return s;
  const auto bad = [](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "planes: " + what); };
  if (!(o.distance_threshold >= 0.0 && o.distance_threshold <= 1.0)) return bad("distance_threshold must be in [0, 1] m");
  if (o.min_plane_points < 3) return bad("min_plane_points must be >= 3");
  if (!(o.coplanar_angle_deg > 0.0 && o.coplanar_angle_deg <= 45.0)) return bad("coplanar_angle_deg must be in (0, 45]");
  if (!(o.coplanar_distance > 0.0 && o.coplanar_distance <= 1.0)) return bad("coplanar_distance must be in (0, 1] m");
  if (!(o.merge_gap >= 0.0 && o.merge_gap <= 10.0)) return bad("merge_gap must be in [0, 10] m");
  if (!(o.support_radius >= 0.0 && o.support_radius <= 10.0)) return bad("support_radius must be in [0, 10] m");
  return Status::Ok();
}

Result<PlaneSegmentation> SegmentPlanes(PointCloud& cloud, const PlaneSegmentationOptions& o, const Progress& progress) {
  if (Status s = ValidatePlaneSegmentationOptions(o); !s.ok()) return s.error();
  SurfacePreparationOptions prep;
  prep.regions = o.regions;
  prep.regions.threads = o.threads;
  auto prepared = PrepareSurfaces(cloud, prep, progress.Sub(0.0, 0.6));
  if (!prepared.ok()) return prepared.error();
  PlaneSegmentation out;
  out.scale = prepared->scale;
  out.curvature_threshold = prepared->regions.curvature_threshold;
  out.grown_regions = prepared->regions.regions.size();
  out.distance_threshold = o.distance_threshold > 0 ? o.distance_threshold
                                                    : std::max(kMinDistanceThreshold, 3.0 * out.scale.noise);
  const double spacing = std::max(out.scale.spacing, 1e-4);
  const double gap = o.merge_gap > 0 ? o.merge_gap : std::max(kMinMergeGap, kMergeGapSpacings * spacing);
  const double support_radius = o.support_radius > 0 ? o.support_radius : kSupportSpacings * spacing;

  const auto& positions = cloud.positions();
  std::vector<Fitted> regions;
  for (const auto& r : prepared->regions.regions) {
    if (auto fit = FitRegion(positions, r, out.distance_threshold)) regions.push_back(std::move(*fit));
  }
  if (!progress.Update("planes", 0.7)) return MakeError(ErrorCode::kCancelled, "planes: cancelled");
  const KdTree tree(positions);
  regions = MergeCoplanar(positions, tree, std::move(regions), o, gap, out.distance_threshold, out.merged_regions);
  std::sort(regions.begin(), regions.end(), [](const Fitted& a, const Fitted& b) {
    return a.points.size() != b.points.size() ? a.points.size() > b.points.size() : a.points[0] < b.points[0];
  });
  out.labels.assign(cloud.size(), -1);
  for (auto& r : regions) {
    if (r.points.size() < o.min_plane_points) {
      ++out.clutter_regions;
      continue;
    }
    const auto id = static_cast<int32_t>(out.planes.size());
    for (uint32_t p : r.points) out.labels[p] = id;
    out.planes.push_back({std::move(r.points), {}, r.plane, r.regions});
  }
  out.clutter_points = static_cast<size_t>(std::count(out.labels.begin(), out.labels.end(), -1));
  if (!progress.Update("planes", 0.85)) return MakeError(ErrorCode::kCancelled, "planes: cancelled");
  AddSupport(tree, out.planes, out.labels, support_radius, out.distance_threshold, o.threads);
  progress.Update("planes", 1.0);
  return out;
}

}  // namespace asbuilt
