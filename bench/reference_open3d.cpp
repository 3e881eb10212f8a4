#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>

#include <chrono>

#include "bench/reference_libraries.h"

namespace asbuilt::bench {

size_t Open3dReadPly(const std::string& path) {
  open3d::geometry::PointCloud cloud;
  open3d::io::ReadPointCloudOption opt;
  opt.print_progress = false;
  if (!open3d::io::ReadPointCloud(path, cloud, opt)) return 0;
  return cloud.points_.size();
}

double Open3dNormals(const std::vector<Eigen::Vector3f>& points, int k,
                     std::vector<Eigen::Vector3f>& normals) {
  open3d::geometry::PointCloud cloud;
  cloud.points_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) cloud.points_[i] = points[i].cast<double>();
  const auto start = std::chrono::steady_clock::now();
  // fast_normal_computation = true is Open3D's default closed-form solver.
  cloud.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(k), true);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  normals.resize(cloud.normals_.size());
  for (size_t i = 0; i < normals.size(); ++i) normals[i] = cloud.normals_[i].cast<float>();
  return seconds;
}

}  // namespace asbuilt::bench
