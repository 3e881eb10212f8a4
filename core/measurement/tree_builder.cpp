#include "core/measurement/tree_builder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <set>
#include <string>

namespace asbuilt {

namespace {

constexpr int kMinCommonBins = 3;
constexpr int kMaxBinGap = 5;            // holes along an edge this many bins long do not cut it
constexpr double kMinCornerDeterminant = 0.05;
constexpr double kCornerReachBins = 4.0; // a corner lies this close to the ends of its lines' support
constexpr double kMinEdgeCoverage = 0.5;
constexpr double kOpenEndBins = 3.0;     // support beyond the last corner by more than this gives an open edge

struct Frame {
  double adjacency = 0.0;  // m
  double bin = 0.0;        // m
};

// Where along a line two planes' supports both come close to it.
struct LineSupport {
  std::vector<int64_t> common_bins;  // ascending
  double begin = 0.0, end = 0.0;     // t of the chained common stretch
  bool adjacent = false;
};

std::set<int64_t> NearBins(const PointCloud& cloud, const std::vector<uint32_t>& support, const Eigen::Vector3d& point,
                           const Eigen::Vector3d& direction, const Frame& f) {
  std::set<int64_t> bins;
  for (uint32_t p : support) {
    const Eigen::Vector3d q = cloud.positions()[p].cast<double>() - point;
    const double t = q.dot(direction);
    if ((q - t * direction).squaredNorm() <= f.adjacency * f.adjacency) {
      bins.insert(static_cast<int64_t>(std::floor(t / f.bin)));
    }
  }
  return bins;
}

LineSupport FindLineSupport(const PointCloud& cloud, const PlaneNode& a, const PlaneNode& b,
                            const Eigen::Vector3d& point, const Eigen::Vector3d& direction, const Frame& f) {
  const auto bins_a = NearBins(cloud, a.support, point, direction, f);
  const auto bins_b = NearBins(cloud, b.support, point, direction, f);
  LineSupport s;
  std::set_intersection(bins_a.begin(), bins_a.end(), bins_b.begin(), bins_b.end(), std::back_inserter(s.common_bins));
  // Chains of common bins with gaps of at most kMaxBinGap; the line's
  // support spans the chains of kMinCommonBins bins or more.
  bool any = false;
  for (size_t i = 0; i < s.common_bins.size();) {
    size_t j = i;
    while (j + 1 < s.common_bins.size() && s.common_bins[j + 1] - s.common_bins[j] <= kMaxBinGap + 1) ++j;
    if (j - i + 1 >= static_cast<size_t>(kMinCommonBins)) {
      const double begin = static_cast<double>(s.common_bins[i]) * f.bin;
      const double end = static_cast<double>(s.common_bins[j] + 1) * f.bin;
      s.begin = any ? std::min(s.begin, begin) : begin;
      s.end = any ? std::max(s.end, end) : end;
      any = true;
    }
    i = j + 1;
  }
  s.adjacent = any;
  return s;
}

// Unit direction in plane `p`, perpendicular to the line, towards the
// plane's support points near the line's supported stretch [begin, end]
// (into the face). Only that stretch counts: an end face of an inverted T
// lies on both sides of the ledge's line, but beside the ledge only below it.
Eigen::Vector3d IntoFace(const PointCloud& cloud, const PlaneNode& p, const Eigen::Vector3d& point,
                         const Eigen::Vector3d& direction, double begin, double end, const Frame& f) {
  Eigen::Vector3d u = p.plane.normal.cross(direction).normalized();
  double sum = 0.0;
  const double reach = 4.0 * f.adjacency;
  for (uint32_t i : p.support) {
    const Eigen::Vector3d q = cloud.positions()[i].cast<double>() - point;
    const double t = q.dot(direction);
    if (t < begin || t > end) continue;
    const Eigen::Vector3d off = q - t * direction;
    if (off.squaredNorm() <= reach * reach) sum += off.dot(u);
  }
  return sum >= 0 ? u : Eigen::Vector3d(-u);
}

struct Candidate {
  int i = 0, j = 0;
  double begin = 0.0, end = 0.0;  // supported stretch along the line as first found
};

// Flips that make the normals consistent over the adjacency graph, the
// free sign chosen so that faces point away from the centre (area-weighted).
std::vector<bool> OrientationFlips(const PointCloud& cloud, const std::vector<PlaneNode>& planes,
                                   const std::vector<Candidate>& lines, const Frame& f) {
  const size_t n = planes.size();
  // needs_flip[e]: whether planes i and j of line e disagree as they are.
  std::vector<std::vector<std::pair<size_t, bool>>> graph(n);
  for (const auto& c : lines) {
    const PlaneNode &a = planes[static_cast<size_t>(c.i)], &b = planes[static_cast<size_t>(c.j)];
    Eigen::Vector3d point, direction;
    IntersectPlanes(a.plane, b.plane, 0.5 * (a.plane.centroid + b.plane.centroid), point, direction);
    const Eigen::Vector3d ua = IntoFace(cloud, a, point, direction, c.begin, c.end, f);
    const Eigen::Vector3d ub = IntoFace(cloud, b, point, direction, c.begin, c.end, f);
    const bool disagree = (a.plane.normal.dot(ub) < 0) != (b.plane.normal.dot(ua) < 0);
    graph[static_cast<size_t>(c.i)].emplace_back(static_cast<size_t>(c.j), disagree);
    graph[static_cast<size_t>(c.j)].emplace_back(static_cast<size_t>(c.i), disagree);
  }
  std::vector<int> flip(n, -1);
  for (size_t start = 0; start < n; ++start) {
    if (flip[start] >= 0) continue;
    flip[start] = 0;
    std::queue<size_t> queue;
    queue.push(start);
    std::vector<size_t> members;
    while (!queue.empty()) {
      const size_t p = queue.front();
      queue.pop();
      members.push_back(p);
      for (const auto& [q, disagree] : graph[p]) {
        if (flip[q] >= 0) continue;
        flip[q] = flip[p] ^ static_cast<int>(disagree);
        queue.push(q);
      }
    }
    // The free sign of this connected set of faces.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double weight = 0.0;
    for (size_t m : members) {
      centre += planes[m].plane.centroid * static_cast<double>(planes[m].support.size());
      weight += static_cast<double>(planes[m].support.size());
    }
    centre /= weight;
    double vote = 0.0;
    for (size_t m : members) {
      const double s = planes[m].plane.normal.dot(planes[m].plane.centroid - centre) * (flip[m] ? -1.0 : 1.0);
      vote += planes[m].area * (s >= 0 ? 1.0 : -1.0);
    }
    if (vote < 0) {
      for (size_t m : members) flip[m] ^= 1;
    }
  }
  return std::vector<bool>(flip.begin(), flip.end());
}

double SupportArea(const PointCloud& cloud, const PlaneNode& p, double cell) {
  std::set<std::pair<int64_t, int64_t>> cells;
  for (uint32_t i : p.support) {
    const Eigen::Vector3d q = cloud.positions()[i].cast<double>() - p.plane.centroid;
    cells.emplace(static_cast<int64_t>(std::floor(q.dot(p.plane.axis1) / cell)),
                  static_cast<int64_t>(std::floor(q.dot(p.plane.axis2) / cell)));
  }
  return static_cast<double>(cells.size()) * cell * cell;
}

double Coverage(const LineSupport& s, double t0, double t1, const Frame& f) {
  const auto b0 = static_cast<int64_t>(std::floor(t0 / f.bin)), b1 = static_cast<int64_t>(std::floor(t1 / f.bin));
  if (b1 < b0) return 0.0;
  const auto lo = std::lower_bound(s.common_bins.begin(), s.common_bins.end(), b0);
  const auto hi = std::upper_bound(s.common_bins.begin(), s.common_bins.end(), b1);
  return static_cast<double>(hi - lo) / static_cast<double>(b1 - b0 + 1);
}

void AddCorners(MeasurementTree& tree, const Frame& f) {
  const auto& planes = tree.planes();
  const int n = static_cast<int>(planes.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const LineNode* ij = tree.FindLine({i, j});
      if (!ij) continue;
      for (int k = j + 1; k < n; ++k) {
        const LineNode* ik = tree.FindLine({i, k});
        const LineNode* jk = tree.FindLine({j, k});
        if (!ik || !jk) continue;
        Eigen::Vector3d x;
        if (!IntersectPlanes(planes[i].plane, planes[j].plane, planes[k].plane, x)) continue;
        bool near = true;
        for (const LineNode* line : {ij, ik, jk}) {
          const double t = line->direction.dot(x - line->point);
          const double reach = kCornerReachBins * f.bin;
          near = near && t >= line->support_begin - reach && t <= line->support_end + reach;
        }
        if (near) (void)tree.AddCorner({{i, j, k}, x});
      }
    }
  }
}

void AddEdges(MeasurementTree& tree, const std::vector<LineSupport>& supports, const Frame& f) {
  for (size_t l = 0; l < tree.lines().size(); ++l) {
    const LineNode& line = tree.lines()[l];
    const LineSupport& s = supports[l];
    auto at = [&](double t) { return Eigen::Vector3d(line.point + t * line.direction); };
    std::vector<std::pair<double, CornerId>> corners;
    for (const CornerId& c : line.corners) {
      corners.emplace_back(line.direction.dot(tree.FindCorner(c)->position - line.point), c);
    }
    const double open_margin = kOpenEndBins * f.bin;
    if (corners.empty()) {
      tree.AddEdge({line.id, at(s.begin), at(s.end), std::nullopt, std::nullopt, s.begin, s.end});
      continue;
    }
    if (s.begin < corners.front().first - open_margin) {
      tree.AddEdge({line.id, at(s.begin), at(corners.front().first), std::nullopt, corners.front().second, s.begin,
                    corners.front().first});
    }
    for (size_t c = 0; c + 1 < corners.size(); ++c) {
      const auto& [t0, id0] = corners[c];
      const auto& [t1, id1] = corners[c + 1];
      if (Coverage(s, t0, t1, f) >= kMinEdgeCoverage) tree.AddEdge({line.id, at(t0), at(t1), id0, id1, t0, t1});
    }
    if (s.end > corners.back().first + open_margin) {
      tree.AddEdge({line.id, at(corners.back().first), at(s.end), corners.back().second, std::nullopt,
                    corners.back().first, s.end});
    }
  }
}

}  // namespace

bool IntersectPlanes(const PlaneFit& a, const PlaneFit& b, const Eigen::Vector3d& near, Eigen::Vector3d& point,
                     Eigen::Vector3d& direction) {
  const Eigen::Vector3d cross = a.normal.cross(b.normal);
  if (!(cross.norm() > 1e-9)) return false;
  direction = cross.normalized();
  // point = near + alpha a.n + beta b.n on both planes.
  Eigen::Matrix2d m;
  m << 1.0, a.normal.dot(b.normal), a.normal.dot(b.normal), 1.0;
  const Eigen::Vector2d rhs(-a.Distance(near), -b.Distance(near));
  const Eigen::Vector2d ab = m.inverse() * rhs;
  point = near + ab[0] * a.normal + ab[1] * b.normal;
  return true;
}

bool IntersectPlanes(const PlaneFit& a, const PlaneFit& b, const PlaneFit& c, Eigen::Vector3d& point) {
  Eigen::Matrix3d m;
  m.row(0) = a.normal.transpose();
  m.row(1) = b.normal.transpose();
  m.row(2) = c.normal.transpose();
  if (!(std::abs(m.determinant()) >= kMinCornerDeterminant)) return false;
  point = m.fullPivLu().solve(Eigen::Vector3d(-a.d, -b.d, -c.d));
  return point.allFinite();
}

Result<MeasurementTree> BuildMeasurementTree(const PointCloud& cloud, const PlaneSegmentation& seg,
                                             const TreeOptions& o) {
  if (!(o.adjacency_distance >= 0.0 && o.adjacency_distance <= 10.0) ||
      !(o.min_line_angle_deg > 0.0 && o.min_line_angle_deg < 90.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "measurement tree: adjacency_distance must be in [0, 10] m and min_line_angle_deg in (0, 90)");
  }
  if (seg.planes.empty()) return MakeError(ErrorCode::kDegenerate, "measurement tree: no planes");
  const double spacing = std::max(seg.scale.spacing, 1e-4);
  Frame f;
  f.adjacency = o.adjacency_distance > 0 ? o.adjacency_distance
                                         : std::max(3.0 * spacing, 3.0 * seg.distance_threshold);
  f.bin = f.adjacency;

  std::vector<PlaneNode> nodes;
  for (const auto& p : seg.planes) {
    PlaneNode node;
    node.points = p.points;
    node.support = p.support;
    node.plane = p.plane;
    node.area = SupportArea(cloud, node, 2.0 * spacing);
    nodes.push_back(std::move(node));
  }
  // Adjacency on the planes as fitted, then orientation, then the lines again with the final normals.
  const double sin_min = std::sin(o.min_line_angle_deg * std::numbers::pi / 180.0);
  std::vector<Candidate> adjacent;
  for (size_t i = 0; i < nodes.size(); ++i) {
    for (size_t j = i + 1; j < nodes.size(); ++j) {
      if (nodes[i].plane.normal.cross(nodes[j].plane.normal).norm() < sin_min) continue;  // parallel
      Eigen::Vector3d point, direction;
      if (!IntersectPlanes(nodes[i].plane, nodes[j].plane, 0.5 * (nodes[i].plane.centroid + nodes[j].plane.centroid),
                           point, direction)) {
        continue;
      }
      const LineSupport support = FindLineSupport(cloud, nodes[i], nodes[j], point, direction, f);
      if (support.adjacent) adjacent.push_back({static_cast<int>(i), static_cast<int>(j), support.begin, support.end});
    }
  }
  const std::vector<bool> flips = OrientationFlips(cloud, nodes, adjacent, f);
  MeasurementTree tree(cloud.origin());
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (flips[i]) nodes[i].plane = nodes[i].plane.Flipped();
    tree.AddPlane(std::move(nodes[i]));
  }
  std::vector<LineSupport> supports;
  for (const auto& c : adjacent) {
    const PlaneNode &a = tree.planes()[static_cast<size_t>(c.i)], &b = tree.planes()[static_cast<size_t>(c.j)];
    LineNode line;
    line.id = {c.i, c.j};
    IntersectPlanes(a.plane, b.plane, 0.5 * (a.plane.centroid + b.plane.centroid), line.point, line.direction);
    LineSupport s = FindLineSupport(cloud, a, b, line.point, line.direction, f);
    line.support_begin = s.begin;
    line.support_end = s.end;
    const Eigen::Vector3d ua = IntoFace(cloud, a, line.point, line.direction, s.begin, s.end, f);
    const Eigen::Vector3d ub = IntoFace(cloud, b, line.point, line.direction, s.begin, s.end, f);
    line.reentrant = a.plane.normal.dot(ub) > 0;
    const double between = std::acos(std::clamp(ua.dot(ub), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    line.interior_angle_deg = line.reentrant ? 360.0 - between : between;
    if (Status st = tree.AddLine(line); !st.ok()) return st.error();
    supports.push_back(std::move(s));
  }
  AddCorners(tree, f);
  AddEdges(tree, supports, f);
  size_t open = 0;
  for (const auto& e : tree.edges()) open += e.open();
  if (tree.lines().empty()) tree.MarkPartial("no two planes are adjacent: no edges or corners");
  if (open > 0) tree.MarkPartial(std::to_string(open) + " edges are open (a corner is missing: an unseen face)");
  for (const auto& p : tree.planes()) {
    if (p.lines.empty() && tree.planes().size() > 1) {
      tree.MarkPartial("plane " + std::to_string(p.id) + " meets no other plane");
    }
  }
  return tree;
}

}  // namespace asbuilt
