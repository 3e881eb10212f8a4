#include "core/synth/bvh.h"

#include <algorithm>

namespace asbuilt::synth {

void Bvh::Build(std::span<const Eigen::AlignedBox3d> boxes) {
  nodes_.clear();
  order_.resize(boxes.size());
  for (uint32_t i = 0; i < boxes.size(); ++i) order_[i] = i;
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size());
  nodes_.emplace_back();
  BuildNode(boxes, 0, 0, static_cast<uint32_t>(boxes.size()));
}

void Bvh::BuildNode(std::span<const Eigen::AlignedBox3d> boxes, uint32_t node, uint32_t begin, uint32_t end) {
  Eigen::AlignedBox3d box, centres;
  for (uint32_t i = begin; i < end; ++i) {
    box.extend(boxes[order_[i]]);
    centres.extend(boxes[order_[i]].center());
  }
  // Pad flat boxes (a floor polygon) a hair so the slab test stays robust.
  nodes_[node].lo = box.min().array() - 1e-9;
  nodes_[node].hi = box.max().array() + 1e-9;
  if (end - begin <= 2) {
    nodes_[node].first = begin;
    nodes_[node].count = end - begin;
    return;
  }
  int axis = 0;
  centres.diagonal().maxCoeff(&axis);
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](uint32_t a, uint32_t b) { return boxes[a].center()[axis] < boxes[b].center()[axis]; });
  const uint32_t left = static_cast<uint32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[node].first = left;
  nodes_[node].count = 0;
  BuildNode(boxes, left, begin, mid);
  BuildNode(boxes, left + 1, mid, end);
}

}  // namespace asbuilt::synth
