#include "core/synth/polygon2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asbuilt::synth {

namespace {
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool SegmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

bool InTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const Eigen::Vector2d& c) {
  return Cross(b - a, p - a) >= 0 && Cross(c - b, p - b) >= 0 && Cross(a - c, p - c) >= 0;
}
}  // namespace

double SignedArea(std::span<const Eigen::Vector2d> ring) {
  double twice = 0.0;
  for (size_t i = 0, n = ring.size(); i < n; ++i) twice += Cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * twice;
}

bool RingContains(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, n = ring.size(), j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

double DistanceToRingBoundary(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, n = ring.size(); i < n; ++i) {
    best = std::min(best, DistanceToSegment(p, ring[i], ring[(i + 1) % n]));
  }
  return best;
}

std::string RingProblem(std::span<const Eigen::Vector2d> ring) {
  const size_t n = ring.size();
  if (n < 3) return "fewer than 3 vertices";
  for (size_t i = 0; i < n; ++i) {
    if (!ring[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite";
    if ((ring[i] - ring[(i + 1) % n]).norm() <= 1e-12) {
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
    }
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
      if (SegmentsCross(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n])) {
        return "edges " + std::to_string(i) + " and " + std::to_string(j) + " cross";
      }
    }
  }
  if (std::abs(SignedArea(ring)) <= 1e-12) return "zero area";
  return {};
}

bool IsReflexVertex(std::span<const Eigen::Vector2d> ring, size_t i) {
  const size_t n = ring.size();
  const Eigen::Vector2d& prev = ring[(i + n - 1) % n];
  const Eigen::Vector2d& next = ring[(i + 1) % n];
  return Cross(ring[i] - prev, next - ring[i]) < 0.0;
}

std::vector<std::array<int, 3>> TriangulateRing(std::span<const Eigen::Vector2d> ring) {
  std::vector<int> left(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) left[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> triangles;
  // O(n^3) worst case, fine for sections of tens of vertices.
  while (left.size() > 3) {
    const size_t m = left.size();
    bool clipped = false;
    for (size_t k = 0; k < m && !clipped; ++k) {
      const int ia = left[(k + m - 1) % m], ib = left[k], ic = left[(k + 1) % m];
      const auto &a = ring[ia], &b = ring[ib], &c = ring[ic];
      if (Cross(b - a, c - b) <= 0.0) continue;  // reflex or flat: not an ear
      bool blocked = false;
      for (int other : left) {
        if (other == ia || other == ib || other == ic) continue;
        if (InTriangle(ring[other], a, b, c)) { blocked = true; break; }
      }
      if (blocked) continue;
      triangles.push_back({ia, ib, ic});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) {  // only collinear leftovers remain: fan them (zero area)
      for (size_t k = 1; k + 1 < left.size(); ++k) triangles.push_back({left[0], left[k], left[k + 1]});
      return triangles;
    }
  }
  triangles.push_back({left[0], left[1], left[2]});
  return triangles;
}

}  // namespace asbuilt::synth
