#include "core/geometry/duplicate_removal.h"

#include <cmath>

#include "core/geometry/finite_check.h"
#include <unordered_map>

#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

namespace {

struct CellHash {
  size_t operator()(const Eigen::Vector3i& c) const {
    return (static_cast<size_t>(c.x()) * 73856093u) ^ (static_cast<size_t>(c.y()) * 19349663u) ^
           (static_cast<size_t>(c.z()) * 83492791u);
  }
};
struct CellEq {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

Result<double> DefaultTolerance(const PointCloud& cloud) {
  if (cloud.size() < 20) return 1e-3;
  const KdTree tree(cloud.positions());
  auto scale = EstimateCloudScale(cloud, tree, {.max_samples = 5000, .threads = 0});
  if (!scale.ok()) {
    if (scale.error().code == ErrorCode::kDegenerate) return 1e-3;  // e.g. all points coincide
    return scale.error();
  }
  return std::min(1e-3, 0.1 * scale->spacing);
}

}  // namespace

Result<DuplicateResult> FindNearDuplicates(const PointCloud& cloud, const DuplicateOptions& options,
                                           const Progress& progress) {
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance)) {
    return MakeError(ErrorCode::kInvalidArgument, "duplicate tolerance must be >= 0 m");
  }
  if (Status s = RequireFinitePositions(cloud, "duplicate removal"); !s.ok()) return s.error();
  DuplicateResult result;
  if (options.tolerance > 0.0) {
    result.tolerance = options.tolerance;
  } else {
    auto tol = DefaultTolerance(cloud);
    if (!tol.ok()) return tol.error();
    result.tolerance = *tol;
  }
  const double inv = 1.0 / result.tolerance;
  const float tol_sq = static_cast<float>(result.tolerance * result.tolerance);
  const auto& pts = cloud.positions();
  // Grid of cell = tolerance: a duplicate of p is in p's cell or a neighbour.
  std::unordered_map<Eigen::Vector3i, std::vector<uint32_t>, CellHash, CellEq> grid;
  grid.reserve(pts.size());
  result.kept.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    if ((i & 0xffff) == 0 && !progress.Update("duplicates", static_cast<double>(i) / pts.size())) {
      return MakeError(ErrorCode::kCancelled, "duplicate removal cancelled");
    }
    const Eigen::Vector3i cell = (pts[i].cast<double>() * inv).array().floor().cast<int>();
    bool duplicate = false;
    for (int dx = -1; dx <= 1 && !duplicate; ++dx) {
      for (int dy = -1; dy <= 1 && !duplicate; ++dy) {
        for (int dz = -1; dz <= 1 && !duplicate; ++dz) {
          const auto it = grid.find(cell + Eigen::Vector3i(dx, dy, dz));
          if (it == grid.end()) continue;
          for (const uint32_t j : it->second) {
            if ((pts[j] - pts[i]).squaredNorm() <= tol_sq) {
              duplicate = true;
              break;
            }
          }
        }
      }
    }
    if (duplicate) continue;
    grid[cell].push_back(static_cast<uint32_t>(i));
    result.kept.push_back(static_cast<uint32_t>(i));
  }
  result.removed = pts.size() - result.kept.size();
  progress.Update("duplicates", 1.0);
  return result;
}

Result<PointCloud> RemoveNearDuplicates(const PointCloud& cloud, const DuplicateOptions& options,
                                        const Progress& progress) {
  auto found = FindNearDuplicates(cloud, options, progress);
  if (!found.ok()) return found.error();
  return cloud.Gather(found->kept);
}

}  // namespace asbuilt
