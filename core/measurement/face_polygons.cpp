#include "core/measurement/face_polygons.h"

#include <Eigen/Geometry>
#include <limits>

namespace asbuilt {

namespace {

constexpr double kJoin = 1e-6;  // m: edges meeting at one corner share its exact point

struct Segment {
  Eigen::Vector3d a, b;
  bool used = false;
};

// Chains segments: from the current end the next segment touching it, else
// the nearest loose end (a gap).
std::vector<Eigen::Vector3d> Chain(std::vector<Segment>& segs, bool& gap) {
  std::vector<Eigen::Vector3d> loop = {segs[0].a, segs[0].b};
  segs[0].used = true;
  for (size_t placed = 1; placed < segs.size(); ++placed) {
    const Eigen::Vector3d end = loop.back();
    size_t best = 0;
    bool flip = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t s = 0; s < segs.size(); ++s) {
      if (segs[s].used) continue;
      const double da = (segs[s].a - end).norm(), db = (segs[s].b - end).norm();
      if (std::min(da, db) < best_d) {
        best_d = std::min(da, db);
        best = s;
        flip = db < da;
      }
    }
    segs[best].used = true;
    gap = gap || best_d > kJoin;
    const Eigen::Vector3d& from = flip ? segs[best].b : segs[best].a;
    const Eigen::Vector3d& to = flip ? segs[best].a : segs[best].b;
    if (best_d > kJoin) loop.push_back(from);
    loop.push_back(to);
  }
  if ((loop.back() - loop.front()).norm() <= kJoin) {
    loop.pop_back();
  } else {
    gap = true;
  }
  return loop;
}

}  // namespace

std::vector<FacePolygon> FacePolygons(const MeasurementTree& tree) {
  std::vector<FacePolygon> out;
  for (const auto& plane : tree.planes()) {
    std::vector<Segment> segs;
    for (const auto& e : tree.edges()) {
      if (e.line.i == plane.id || e.line.j == plane.id) segs.push_back({tree.Global(e.start), tree.Global(e.end)});
    }
    if (segs.size() < 2) continue;
    FacePolygon face;
    face.plane = plane.id;
    face.vertices = Chain(segs, face.closed_by_gap);
    // Newell's normal; reversed to turn counter-clockwise about the outward one.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const Eigen::Vector3d c = face.vertices[0];
    for (size_t i = 0; i < face.vertices.size(); ++i) {
      n += (face.vertices[i] - c).cross(face.vertices[(i + 1) % face.vertices.size()] - c);
    }
    if (n.dot(plane.plane.normal) < 0) std::reverse(face.vertices.begin(), face.vertices.end());
    out.push_back(std::move(face));
  }
  return out;
}

}  // namespace asbuilt
