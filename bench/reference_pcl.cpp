#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <chrono>

#include "bench/reference_libraries.h"

namespace asbuilt::bench {

size_t PclReadPly(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPLYFile(path, cloud) < 0) return 0;
  return cloud.size();
}

size_t PclReadPcd(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile(path, cloud) < 0) return 0;
  return cloud.size();
}

double PclNormals(const std::vector<Eigen::Vector3f>& points, int k, int threads,
                  std::vector<Eigen::Vector3f>& normals) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x();
    (*cloud)[i].y = points[i].y();
    (*cloud)[i].z = points[i].z();
  }
  pcl::PointCloud<pcl::Normal> out;
  const auto start = std::chrono::steady_clock::now();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(threads));
  ne.setInputCloud(cloud);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(k);
  ne.compute(out);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  normals.resize(out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    normals[i] = Eigen::Vector3f(out[i].normal_x, out[i].normal_y, out[i].normal_z);
  }
  return seconds;
}

}  // namespace asbuilt::bench
