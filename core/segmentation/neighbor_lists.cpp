#include "core/segmentation/neighbor_lists.h"

#include <algorithm>
#include <string>

#include "core/common/parallel_for.h"

namespace asbuilt {

Result<NeighborLists> FindNeighborLists(std::span<const Eigen::Vector3f> points, const KdTree& tree,
                                        const NeighborListOptions& options, const Progress& progress,
                                        const NeighborVisitor& visit) {
  if (options.k < 1 || options.k > 1000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighbour lists: k must be in 1..1000, got " + std::to_string(options.k));
  }
  if (points.empty()) return MakeError(ErrorCode::kInvalidData, "neighbour lists: the cloud is empty");
  if (tree.size() != points.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "neighbour lists: the k-d tree was built on another cloud");
  }
  NeighborLists lists;
  lists.k = static_cast<int>(std::min<size_t>(static_cast<size_t>(options.k), points.size()));
  const size_t k = static_cast<size_t>(lists.k);
  lists.indices.resize(points.size() * k);
  // Each point's query is independent of the others, so the lists are the
  // same for any thread count and chunking.
  const bool ok = ParallelFor(points.size(), 2048, options.threads, [&](size_t begin, size_t end, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    idx.reserve(k);
    d2.reserve(k);
    for (size_t i = begin; i < end; ++i) {
      tree.Knn(points[i], lists.k, idx, d2);
      // A k-d tree over n >= k points always finds k; pad defensively with the
      // point itself (a self-loop changes nothing in region growing).
      idx.resize(k, static_cast<uint32_t>(i));
      std::copy(idx.begin(), idx.end(), lists.indices.begin() + static_cast<std::ptrdiff_t>(i * k));
      if (visit) visit(i, idx);
    }
  }, progress, "neighbours");
  if (!ok) return MakeError(ErrorCode::kCancelled, "neighbour lists cancelled");
  return lists;
}

}  // namespace asbuilt
