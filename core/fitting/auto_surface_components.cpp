#include "core/fitting/auto_surface_components.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

namespace asbuilt {

namespace {

struct CellGrid {
  std::vector<int64_t> cell_of;  // per input point
  int64_t wrap = 0;              // > 0: the second coordinate wraps round modulo this
};

int64_t Key(int64_t a, int64_t b) { return (a << 32) ^ (b & 0xffffffffLL); }

int64_t Find(std::vector<int64_t>& parent, int64_t i) {
  while (parent[static_cast<size_t>(i)] != i) {
    parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    i = parent[static_cast<size_t>(i)];
  }
  return i;
}

// Cells are (a, b) pairs packed in one key; `keys` are the sorted distinct
// keys; neighbours are found by binary search, so memory follows the points
// and not the extent of the surface (a 24 m floor at 2 cm cells).
std::vector<uint32_t> Largest(std::span<const uint32_t> points, const std::vector<std::pair<int64_t, int64_t>>& ab,
                              int64_t wrap) {
  if (points.empty()) return {};
  std::vector<int64_t> keys(ab.size());
  for (size_t k = 0; k < ab.size(); ++k) keys[k] = Key(ab[k].first, ab[k].second);
  std::vector<int64_t> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  auto index_of = [&](int64_t key) -> int64_t {
    auto it = std::lower_bound(sorted.begin(), sorted.end(), key);
    return it != sorted.end() && *it == key ? it - sorted.begin() : -1;
  };
  std::vector<int64_t> parent(sorted.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::pair<int64_t, int64_t>> cells(sorted.size());
  for (size_t k = 0; k < ab.size(); ++k) cells[static_cast<size_t>(index_of(keys[k]))] = ab[k];
  for (size_t c = 0; c < cells.size(); ++c) {
    const auto [a, b] = cells[c];
    for (int da = 0; da <= 1; ++da) {
      for (int db = -1; db <= 1; ++db) {
        if (da == 0 && db <= 0) continue;  // each unordered pair once
        int64_t nb = b + db;
        if (wrap > 0) nb = ((nb % wrap) + wrap) % wrap;
        const int64_t other = index_of(Key(a + da, nb));
        if (other < 0) continue;
        const int64_t ra = Find(parent, static_cast<int64_t>(c)), rb = Find(parent, other);
        if (ra != rb) parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
      }
    }
  }
  // Count points per root; the first point (ascending index) of each root breaks ties.
  std::vector<size_t> count(sorted.size(), 0);
  std::vector<uint32_t> first(sorted.size(), UINT32_MAX);
  std::vector<int64_t> root_of(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    root_of[k] = Find(parent, index_of(keys[k]));
    ++count[static_cast<size_t>(root_of[k])];
    first[static_cast<size_t>(root_of[k])] = std::min(first[static_cast<size_t>(root_of[k])], points[k]);
  }
  size_t best = 0;
  for (size_t r = 1; r < count.size(); ++r) {
    if (count[r] > count[best] || (count[r] == count[best] && first[r] < first[best])) best = r;
  }
  std::vector<uint32_t> out;
  out.reserve(count[best]);
  for (size_t k = 0; k < points.size(); ++k) {
    if (static_cast<size_t>(root_of[k]) == best) out.push_back(points[k]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<uint32_t> LargestCylinderComponent(std::span<const Eigen::Vector3f> positions,
                                               std::span<const uint32_t> points, const Cylinder& cylinder,
                                               double cell_m) {
  if (points.empty() || !(cell_m > 0.0)) return {};
  const Eigen::Vector3d d = cylinder.direction.normalized();
  const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
  const double circumference = 2.0 * std::numbers::pi * std::max(cylinder.radius, 1e-6);
  const int64_t around = std::max<int64_t>(1, static_cast<int64_t>(std::floor(circumference / cell_m)));
  std::vector<std::pair<int64_t, int64_t>> ab(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d q = positions[points[k]].cast<double>() - cylinder.point;
    const double phi = std::atan2(q.dot(v), q.dot(u)) + std::numbers::pi;  // [0, 2 pi]
    const int64_t b = std::min<int64_t>(around - 1, static_cast<int64_t>(phi / (2.0 * std::numbers::pi) * around));
    ab[k] = {static_cast<int64_t>(std::floor(q.dot(d) / cell_m)), b};
  }
  return Largest(points, ab, around);
}

std::vector<uint32_t> LargestPlaneComponent(std::span<const Eigen::Vector3f> positions,
                                            std::span<const uint32_t> points, const AutoPlane& plane,
                                            double cell_m) {
  if (points.empty() || !(cell_m > 0.0)) return {};
  const Eigen::Vector3d n = plane.normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<std::pair<int64_t, int64_t>> ab(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d q = positions[points[k]].cast<double>();
    ab[k] = {static_cast<int64_t>(std::floor(q.dot(u) / cell_m)), static_cast<int64_t>(std::floor(q.dot(v) / cell_m))};
  }
  return Largest(points, ab, 0);
}

}  // namespace asbuilt
