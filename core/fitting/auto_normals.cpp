#include "core/fitting/auto_normals.h"

#include <atomic>
#include <cmath>
#include <limits>

#include "core/common/parallel_for.h"
#include "core/geometry/local_pca.h"
#include "core/geometry/local_quadric.h"

namespace asbuilt {

namespace {

bool KeepsCloudNormal(const PointCloud& cloud, uint32_t i, float max_curvature) {
  if (!cloud.has_normals() || !cloud.normals()[i].allFinite() || !(cloud.normals()[i].squaredNorm() > 0.0f)) {
    return false;
  }
  if (max_curvature < 0.0f || !cloud.has_curvature()) return true;
  const float c = cloud.curvature()[i];
  return std::isfinite(c) && c <= max_curvature;
}

}  // namespace

std::vector<Eigen::Vector3f> DetectionNormals(const PointCloud& cloud, const KdTree& tree,
                                              std::span<const uint32_t> points,
                                              const DetectionNormalsOptions& options, const Progress& progress,
                                              bool& cancelled, size_t* reestimated) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> normals(cloud.size(), Eigen::Vector3f::Constant(nan));
  std::atomic<size_t> redone{0};
  const auto& pts = cloud.positions();
  cancelled = !ParallelFor(
      points.size(), 4096, options.threads,
      [&](size_t begin, size_t end, int) {
        std::vector<uint32_t> idx;
        std::vector<float> d2;
        size_t local = 0;
        for (size_t k = begin; k < end; ++k) {
          const uint32_t i = points[k];
          if (KeepsCloudNormal(cloud, i, options.max_kept_curvature)) {
            normals[i] = cloud.normals()[i];
            continue;
          }
          ++local;
          tree.Knn(pts[i], options.k, idx, d2);
          const LocalPca pca = ComputeLocalPca(pts, idx, pts[i]);
          if (!pca.valid) continue;
          normals[i] = pca.normal;
          const LocalQuadric q = FitLocalQuadric(pts, idx, pts[i], pca);
          if (q.valid) {
            // The tangent plane at the point itself (the frame's origin is the point).
            const Eigen::Vector3d nl(-q.coefficients[3], -q.coefficients[4], 1.0);
            normals[i] = (q.frame * nl.normalized()).cast<float>();
          }
        }
        redone += local;
      },
      progress, "cylinder detection: normals");
  if (reestimated) *reestimated = redone.load();
  return normals;
}

}  // namespace asbuilt
