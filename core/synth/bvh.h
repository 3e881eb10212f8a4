// A bounding volume hierarchy over primitive boxes, so that a ray tests only
// the few primitives whose boxes it crosses. Built once (median split on the
// longest axis of the box centres); traversal is a header template so the
// primitive test inlines.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "core/synth/surface.h"

namespace asbuilt::synth {

class Bvh {
 public:
  void Build(std::span<const Eigen::AlignedBox3d> boxes);
  bool empty() const { return nodes_.empty(); }
  size_t node_count() const { return nodes_.size(); }

  // Calls visit(primitive, t_max) for each primitive whose box the ray
  // enters before t_max, near boxes first. visit may lower t_max (closest
  // hit) and returns true to stop (any hit).
  template <typename Visit>
  void Traverse(const Ray& ray, Visit&& visit) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    uint32_t first = 0;  // leaf: first primitive in order_; inner: left child (right = left + 1)
    uint32_t count = 0;  // > 0: leaf
  };
  void BuildNode(std::span<const Eigen::AlignedBox3d> boxes, uint32_t node, uint32_t begin, uint32_t end);
  static bool Entry(const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv,
                    double t_min, double t_max, double& t_enter);

  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;
};

inline bool Bvh::Entry(const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv,
                       double t_min, double t_max, double& t_enter) {
  double lo = t_min, hi = t_max;
  for (int k = 0; k < 3; ++k) {
    double t0 = (node.lo[k] - origin[k]) * inv[k];
    double t1 = (node.hi[k] - origin[k]) * inv[k];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (origin on a slab of a flat box, direction 0) fails both tests: keep going.
    if (t0 > lo) lo = t0;
    if (t1 < hi) hi = t1;
    if (lo > hi) return false;
  }
  t_enter = lo;
  return true;
}

template <typename Visit>
void Bvh::Traverse(const Ray& ray, Visit&& visit) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3d inv = ray.direction.cwiseInverse();
  double t_max = ray.t_max;
  struct Item { uint32_t node; double t_enter; };
  Item stack[128];
  int top = 0;
  double t_enter = 0.0;
  if (!Entry(nodes_[0], ray.origin, inv, ray.t_min, t_max, t_enter)) return;
  stack[top++] = {0, t_enter};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.t_enter > t_max) continue;
    const Node& node = nodes_[item.node];
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        if (visit(order_[i], t_max)) return;
      }
      continue;
    }
    double ta = 0.0, tb = 0.0;
    const bool a = Entry(nodes_[node.first], ray.origin, inv, ray.t_min, t_max, ta);
    const bool b = Entry(nodes_[node.first + 1], ray.origin, inv, ray.t_min, t_max, tb);
    if (a && b) {  // far child first on the stack, so the near one pops first
      if (ta <= tb) {
        stack[top++] = {node.first + 1, tb};
        stack[top++] = {node.first, ta};
      } else {
        stack[top++] = {node.first, ta};
        stack[top++] = {node.first + 1, tb};
      }
    } else if (a) {
      stack[top++] = {node.first, ta};
    } else if (b) {
      stack[top++] = {node.first + 1, tb};
    }
  }
}

}  // namespace asbuilt::synth
