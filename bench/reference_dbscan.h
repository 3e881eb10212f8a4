// The clustering references of the DBSCAN benchmark, behind a plain
// interface (Open3D and PCL headers stay in reference_dbscan.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace asbuilt::bench {

// Open3D's PointCloud::ClusterDBSCAN(eps, min_points) on the points (as
// doubles); labels per point, -1 = noise. Returns its seconds (the
// conversion excluded).
double Open3dDbscan(const std::vector<Eigen::Vector3f>& points, double eps, int min_points,
                    std::vector<int32_t>& labels);

// PCL's EuclideanClusterExtraction (cluster tolerance eps, clusters of
// min_cluster_size points or more, its own pcl::search::KdTree); labels per
// point, -1 = in no kept cluster. Returns its seconds (tree build included).
double PclEuclideanClusters(const std::vector<Eigen::Vector3f>& points, double eps, int min_cluster_size,
                            std::vector<int32_t>& labels);

}  // namespace asbuilt::bench
