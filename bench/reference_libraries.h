// The reference implementations the benchmarks compare AsBuilt with, behind
// a plain interface so that PCL and Open3D headers stay in their own files.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace asbuilt::bench {

// Each returns the number of points read (0 on failure).
size_t PclReadPly(const std::string& path);
size_t PclReadPcd(const std::string& path);
size_t Open3dReadPly(const std::string& path);

// Normals of `points` with the k nearest neighbours; returns the seconds of
// the estimation itself (tree build included, data conversion excluded).
double PclNormals(const std::vector<Eigen::Vector3f>& points, int k, int threads,
                  std::vector<Eigen::Vector3f>& normals);
double Open3dNormals(const std::vector<Eigen::Vector3f>& points, int k,
                     std::vector<Eigen::Vector3f>& normals);

// PCL's preparation as a PCL user writes it: NormalEstimationOMP with the k
// nearest (`threads`), then RegionGrowing with the same k, smoothness (deg),
// curvature threshold and minimum region size, each with its own
// pcl::search::KdTree. Seconds exclude the data conversion.
struct PclPreparation {
  double normals_seconds = 0.0;
  double regions_seconds = 0.0;
  std::vector<int32_t> labels;  // per point: PCL's cluster index, -1 = none
};
PclPreparation PclNormalsAndRegionGrowing(const std::vector<Eigen::Vector3f>& points, int k, int threads,
                                          double smoothness_deg, double curvature_threshold,
                                          size_t min_region_size);
// RegionGrowing alone on given normals and curvature (e.g. AsBuilt's), to
// separate the growth from the normals. Returns its seconds.
double PclRegionGrowing(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                        const std::vector<float>& curvature, int k, double smoothness_deg,
                        double curvature_threshold, size_t min_region_size, std::vector<int32_t>& labels);

}  // namespace asbuilt::bench
