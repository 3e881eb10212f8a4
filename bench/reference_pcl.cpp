#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <chrono>
#include <cmath>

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

namespace {

std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> ToPcl(const std::vector<Eigen::Vector3f>& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  return cloud;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// RegionGrowing on `normals` (with curvature); labels per point.
void GrowPcl(const std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>>& cloud,
             const std::shared_ptr<pcl::PointCloud<pcl::Normal>>& normals, int k, double smoothness_deg,
             double curvature_threshold, size_t min_region_size, std::vector<int32_t>& labels) {
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud(cloud);
  rg.setInputNormals(normals);
  rg.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  rg.setNumberOfNeighbours(static_cast<unsigned>(k));
  rg.setSmoothnessThreshold(static_cast<float>(smoothness_deg * M_PI / 180.0));
  rg.setCurvatureThreshold(static_cast<float>(curvature_threshold));
  rg.setMinClusterSize(static_cast<pcl::uindex_t>(min_region_size));
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  labels.assign(cloud->size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (const auto i : clusters[c].indices) labels[static_cast<size_t>(i)] = static_cast<int32_t>(c);
  }
}

}  // namespace

PclPreparation PclNormalsAndRegionGrowing(const std::vector<Eigen::Vector3f>& points, int k, int threads,
                                          double smoothness_deg, double curvature_threshold,
                                          size_t min_region_size) {
  const auto cloud = ToPcl(points);
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  PclPreparation out;
  auto start = std::chrono::steady_clock::now();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(threads));
  ne.setInputCloud(cloud);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(k);
  ne.compute(*normals);
  out.normals_seconds = SecondsSince(start);
  start = std::chrono::steady_clock::now();
  GrowPcl(cloud, normals, k, smoothness_deg, curvature_threshold, min_region_size, out.labels);
  out.regions_seconds = SecondsSince(start);
  return out;
}

double PclRegionGrowing(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                        const std::vector<float>& curvature, int k, double smoothness_deg,
                        double curvature_threshold, size_t min_region_size, std::vector<int32_t>& labels) {
  const auto cloud = ToPcl(points);
  auto pcl_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl_normals->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    (*pcl_normals)[i] = pcl::Normal(normals[i].x(), normals[i].y(), normals[i].z(), curvature[i]);
  }
  const auto start = std::chrono::steady_clock::now();
  GrowPcl(cloud, pcl_normals, k, smoothness_deg, curvature_threshold, min_region_size, labels);
  return SecondsSince(start);
}

}  // namespace asbuilt::bench
