#include "core/measurement/dimensions.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/measurement/tree_builder.h"
#include "core/measurement/uncertainty.h"

namespace asbuilt {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::vector<PlaneFit> PlanesOf(const MeasurementTree& tree) {
  std::vector<PlaneFit> planes;
  for (const auto& p : tree.planes()) planes.push_back(p.plane);
  return planes;
}

void AddEdgeLengths(const MeasurementTree& tree, std::span<const PlaneFit> planes, std::vector<Dimension>& out) {
  for (size_t k = 0; k < tree.edges().size(); ++k) {
    const EdgeNode& e = tree.edges()[k];
    auto length = [e](std::span<const PlaneFit> p) {
      return (EdgeEndPoint(p, e.line, e.end_corner, e.end) - EdgeEndPoint(p, e.line, e.start_corner, e.start)).norm();
    };
    Dimension d;
    d.name = "edge " + ToString(e.line);
    d.kind = DimensionKind::kEdgeLength;
    d.value = length(planes);
    d.uncertainty = PropagateSigma(planes, length);
    d.planes = {e.line.i, e.line.j};
    d.line = e.line;
    d.edge = k;
    d.open = e.open();
    out.push_back(std::move(d));
  }
}

void AddAngles(const MeasurementTree& tree, std::span<const PlaneFit> planes, std::vector<Dimension>& out) {
  for (const LineNode& line : tree.lines()) {
    const bool reentrant = line.reentrant;
    const LineId id = line.id;
    auto angle = [id, reentrant](std::span<const PlaneFit> p) {
      const double between = std::acos(std::clamp(p[id.i].normal.dot(p[id.j].normal), -1.0, 1.0)) * kDegPerRad;
      return reentrant ? 180.0 + between : 180.0 - between;
    };
    Dimension d;
    d.name = "angle " + ToString(id);
    d.kind = DimensionKind::kAngle;
    d.value = angle(planes);
    d.uncertainty = PropagateSigma(planes, angle);
    d.planes = {id.i, id.j};
    d.line = id;
    out.push_back(std::move(d));
  }
}

void AddFaceDistances(std::span<const PlaneFit> planes, double tolerance_deg, std::vector<Dimension>& out) {
  const double cos_tol = std::cos(tolerance_deg / kDegPerRad);
  for (size_t i = 0; i < planes.size(); ++i) {
    for (size_t j = i + 1; j < planes.size(); ++j) {
      const double dot = planes[i].normal.dot(planes[j].normal);
      if (std::abs(dot) < cos_tol) continue;
      auto distance = [i, j](std::span<const PlaneFit> p) {
        return 0.5 * (std::abs(p[i].Distance(p[j].centroid)) + std::abs(p[j].Distance(p[i].centroid)));
      };
      Dimension d;
      d.name = "faces " + std::to_string(i) + "|" + std::to_string(j);
      d.kind = DimensionKind::kFaceDistance;
      d.value = distance(planes);
      d.uncertainty = PropagateSigma(planes, distance);
      d.planes = {static_cast<int>(i), static_cast<int>(j)};
      d.opposite = dot < 0;
      out.push_back(std::move(d));
    }
  }
}

// Extents of every edge end point along a fixed axis (or height above the ground).
void AddOverall(const MeasurementTree& tree, std::span<const PlaneFit> planes, const DimensionOptions& o,
                std::vector<Dimension>& out) {
  if (tree.edges().empty()) return;
  const Eigen::Vector3d up = o.ground ? o.ground->normal : Eigen::Vector3d::UnitZ();
  const EdgeNode* longest = nullptr;
  for (const auto& e : tree.edges()) {
    const Eigen::Vector3d v = e.end - e.start;
    const double horizontal = (v - v.dot(up) * up).norm();
    if (!longest || horizontal > ((longest->end - longest->start) - (longest->end - longest->start).dot(up) * up).norm()) {
      longest = &e;
    }
  }
  Eigen::Vector3d axis = longest->end - longest->start;
  axis = (axis - axis.dot(up) * up);
  if (!(axis.norm() > 1e-6)) return;
  axis.normalize();
  const Eigen::Vector3d across = up.cross(axis).normalized();
  const std::vector<EdgeNode> edges = tree.edges();
  // A plain PlaneFit, not the optional: GCC 12 at -O3 warns maybe-uninitialized on the copy.
  const PlaneFit ground_plane = o.ground.value_or(PlaneFit{});
  const PlaneFit* ground = o.ground ? &ground_plane : nullptr;
  auto extent = [edges, ground](std::span<const PlaneFit> p, const Eigen::Vector3d& dir, bool above_ground) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& e : edges) {
      for (const auto& x : {EdgeEndPoint(p, e.line, e.start_corner, e.start), EdgeEndPoint(p, e.line, e.end_corner, e.end)}) {
        const double v = above_ground ? ground->Distance(x) : dir.dot(x);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    return above_ground ? hi : hi - lo;
  };
  const struct {
    const char* name;
    Eigen::Vector3d dir;
    bool above_ground;
  } overall[] = {{"overall length", axis, false}, {"overall width", across, false}, {"overall height", up, ground != nullptr}};
  for (const auto& [name, dir, above] : overall) {
    auto f = [extent, dir, above](std::span<const PlaneFit> p) { return extent(p, dir, above); };
    Dimension d;
    d.name = name;
    d.kind = DimensionKind::kFaceDistance;
    d.value = f(planes);
    d.uncertainty = PropagateSigma(planes, f);
    d.overall = true;
    d.opposite = true;
    out.push_back(std::move(d));
  }
}

}  // namespace

std::string_view DimensionKindName(DimensionKind kind) {
  switch (kind) {
    case DimensionKind::kEdgeLength: return "edge_length";
    case DimensionKind::kFaceDistance: return "face_distance";
    case DimensionKind::kAngle: return "angle";
  }
  return "unknown";
}

Eigen::Vector3d EdgeEndPoint(std::span<const PlaneFit> planes, const LineId& line,
                             const std::optional<CornerId>& corner, const Eigen::Vector3d& fixed) {
  Eigen::Vector3d x = fixed;
  if (corner) {
    if (IntersectPlanes(planes[corner->i], planes[corner->j], planes[corner->k], x)) return x;
    return fixed;
  }
  Eigen::Vector3d point, direction;
  if (IntersectPlanes(planes[line.i], planes[line.j], fixed, point, direction)) return point;
  return fixed;
}

std::vector<Dimension> ComputeDimensions(const MeasurementTree& tree, const DimensionOptions& options) {
  const std::vector<PlaneFit> planes = PlanesOf(tree);
  std::vector<Dimension> out;
  AddEdgeLengths(tree, planes, out);
  AddFaceDistances(planes, options.parallel_tolerance_deg, out);
  AddAngles(tree, planes, out);
  AddOverall(tree, planes, options, out);
  return out;
}

}  // namespace asbuilt
