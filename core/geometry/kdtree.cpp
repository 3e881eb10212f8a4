#include "core/geometry/kdtree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace asbuilt {

namespace {

struct PointsAdaptor {
  std::span<const Eigen::Vector3f> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(uint32_t i, size_t dim) const { return pts[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                 PointsAdaptor, 3, uint32_t>;

// k nearest within a radius: nanoflann prunes with worstDist(), which here
// starts at radius^2 instead of infinity.
class BoundedKnnResult {
 public:
  BoundedKnnResult(size_t capacity, float max_sq, uint32_t* idx, float* dist)
      : capacity_(capacity), max_sq_(max_sq), idx_(idx), dist_(dist) {}
  size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  float worstDist() const { return full() ? dist_[capacity_ - 1] : max_sq_; }
  bool addPoint(float d, uint32_t index) {
    if (d > worstDist()) return true;
    size_t i = count_;
    for (; i > 0 && dist_[i - 1] > d; --i) {
      if (i < capacity_) {
        dist_[i] = dist_[i - 1];
        idx_[i] = idx_[i - 1];
      }
    }
    if (i < capacity_) {
      dist_[i] = d;
      idx_[i] = index;
    }
    if (count_ < capacity_) ++count_;
    return true;
  }

 private:
  size_t capacity_;
  size_t count_ = 0;
  float max_sq_;
  uint32_t* idx_;
  float* dist_;
};

// Every point within a radius, appended unsorted.
class RadiusResult {
 public:
  RadiusResult(float max_sq, std::vector<uint32_t>& idx, std::vector<float>& dist)
      : max_sq_(max_sq), idx_(idx), dist_(dist) {}
  size_t size() const { return idx_.size(); }
  bool full() const { return true; }
  float worstDist() const { return max_sq_; }
  bool addPoint(float d, uint32_t index) {
    if (d <= max_sq_) {
      idx_.push_back(index);
      dist_.push_back(d);
    }
    return true;
  }

 private:
  float max_sq_;
  std::vector<uint32_t>& idx_;
  std::vector<float>& dist_;
};

}  // namespace

struct KdTree::Impl {
  PointsAdaptor adaptor;
  std::unique_ptr<Tree> tree;
};

KdTree::KdTree(std::span<const Eigen::Vector3f> points, int leaf_size)
    : points_(points), impl_(std::make_unique<Impl>()) {
  impl_->adaptor.pts = points;
  if (!points.empty()) {
    impl_->tree = std::make_unique<Tree>(
        3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(std::max(leaf_size, 1)));
  }
}

KdTree::~KdTree() = default;

void KdTree::Knn(const Eigen::Vector3f& query, int k, std::vector<uint32_t>& indices,
                 std::vector<float>& sq_distances) const {
  RadiusKnn(query, std::numeric_limits<float>::infinity(), k, indices, sq_distances);
}

void KdTree::RadiusKnn(const Eigen::Vector3f& query, float radius, int max_k,
                       std::vector<uint32_t>& indices, std::vector<float>& sq_distances) const {
  const size_t cap = std::min<size_t>(std::max(max_k, 0), points_.size());
  indices.resize(cap);
  sq_distances.resize(cap);
  if (cap == 0 || !impl_->tree) {
    indices.clear();
    sq_distances.clear();
    return;
  }
  const float max_sq = std::isinf(radius) ? std::numeric_limits<float>::max() : radius * radius;
  BoundedKnnResult result(cap, max_sq, indices.data(), sq_distances.data());
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
  indices.resize(result.size());
  sq_distances.resize(result.size());
}

void KdTree::RadiusCapped(const Eigen::Vector3f& query, float radius, int max_k,
                          std::vector<uint32_t>& indices, std::vector<float>& sq_distances) const {
  // Unbounded radius: every point would be collected first; k nearest instead.
  if (!std::isfinite(radius)) return RadiusKnn(query, radius, max_k, indices, sq_distances);
  Radius(query, radius, indices, sq_distances);
  const size_t cap = static_cast<size_t>(std::max(max_k, 0));
  if (indices.size() <= cap) return;
  // Keep the cap nearest: select on (distance, index) pairs.
  std::vector<std::pair<float, uint32_t>> pairs(indices.size());
  for (size_t i = 0; i < indices.size(); ++i) pairs[i] = {sq_distances[i], indices[i]};
  std::nth_element(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(cap), pairs.end());
  indices.resize(cap);
  sq_distances.resize(cap);
  for (size_t i = 0; i < cap; ++i) {
    sq_distances[i] = pairs[i].first;
    indices[i] = pairs[i].second;
  }
}

void KdTree::Radius(const Eigen::Vector3f& query, float radius, std::vector<uint32_t>& indices,
                    std::vector<float>& sq_distances) const {
  indices.clear();
  sq_distances.clear();
  if (!impl_->tree || !(radius >= 0)) return;
  RadiusResult result(radius * radius, indices, sq_distances);
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
}

}  // namespace asbuilt
