// k-d tree over a cloud's local float positions (nanoflann behind a pimpl,
// so including this header costs nothing). The positions must outlive the
// tree and must not change while it is used. All queries are thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace asbuilt {

class KdTree {
 public:
  explicit KdTree(std::span<const Eigen::Vector3f> points, int leaf_size = 16);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  size_t size() const { return points_.size(); }
  std::span<const Eigen::Vector3f> points() const { return points_; }

  // The k nearest points (a query point of the cloud finds itself first),
  // sorted by distance. Outputs are resized to the number found.
  void Knn(const Eigen::Vector3f& query, int k, std::vector<uint32_t>& indices,
           std::vector<float>& sq_distances) const;
  // All points with distance <= radius, in no particular order.
  void Radius(const Eigen::Vector3f& query, float radius, std::vector<uint32_t>& indices,
              std::vector<float>& sq_distances) const;
  // At most max_k nearest points with distance <= radius, in no particular
  // order: the fast query for per-point statistics (PCA needs no order).
  void RadiusCapped(const Eigen::Vector3f& query, float radius, int max_k,
                    std::vector<uint32_t>& indices, std::vector<float>& sq_distances) const;
  // At most max_k nearest points with distance <= radius, sorted by distance.
  void RadiusKnn(const Eigen::Vector3f& query, float radius, int max_k,
                 std::vector<uint32_t>& indices, std::vector<float>& sq_distances) const;

 private:
  struct Impl;
  std::span<const Eigen::Vector3f> points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asbuilt
