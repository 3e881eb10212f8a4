#include <pcl/ModelCoefficients.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <chrono>

#include "bench/reference_cylinder.h"

namespace asbuilt::bench {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

PclCylinderFit PclFitCylinder(const std::vector<Eigen::Vector3f>& points, const PclCylinderOptions& options) {
  PclCylinderFit out;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  if (cloud->size() < static_cast<size_t>(options.normal_k)) return out;

  auto start = std::chrono::steady_clock::now();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setInputCloud(cloud);
  ne.setKSearch(options.normal_k);
  ne.compute(*normals);
  out.normals_seconds = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_CYLINDER);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setNormalDistanceWeight(options.normal_distance_weight);
  seg.setMaxIterations(options.max_iterations);
  seg.setDistanceThreshold(options.distance_threshold_m);
  seg.setRadiusLimits(options.min_radius_m, options.max_radius_m);
  seg.setInputCloud(cloud);
  seg.setInputNormals(normals);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  out.fit_seconds = SecondsSince(start);

  // Coefficients: point on the axis (3), axis direction (3), radius.
  if (inliers.indices.empty() || coefficients.values.size() != 7) return out;
  const auto& c = coefficients.values;
  out.point = Eigen::Vector3d(c[0], c[1], c[2]);
  out.direction = Eigen::Vector3d(c[3], c[4], c[5]);
  if (!(out.direction.norm() > 0.0)) return out;
  out.direction.normalize();
  out.radius = c[6];
  out.inliers = inliers.indices.size();
  out.found = true;
  return out;
}

}  // namespace asbuilt::bench
