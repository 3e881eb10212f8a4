#include "bench/reference_dbscan.h"

#include <open3d/geometry/PointCloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <chrono>
#include <limits>

namespace asbuilt::bench {

namespace {
double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

double Open3dDbscan(const std::vector<Eigen::Vector3f>& points, double eps, int min_points,
                    std::vector<int32_t>& labels) {
  open3d::geometry::PointCloud cloud;
  cloud.points_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) cloud.points_[i] = points[i].cast<double>();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> out = cloud.ClusterDBSCAN(eps, min_points, false);
  const double seconds = Since(start);
  labels.assign(out.begin(), out.end());
  return seconds;
}

double PclEuclideanClusters(const std::vector<Eigen::Vector3f>& points, double eps, int min_cluster_size,
                            std::vector<int32_t>& labels) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  const auto start = std::chrono::steady_clock::now();
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(eps);
  extraction.setMinClusterSize(min_cluster_size);
  extraction.setMaxClusterSize(std::numeric_limits<int>::max());
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
  const double seconds = Since(start);
  labels.assign(points.size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c].indices) labels[static_cast<size_t>(i)] = static_cast<int32_t>(c);
  }
  return seconds;
}

}  // namespace asbuilt::bench
