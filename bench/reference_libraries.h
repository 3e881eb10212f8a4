// The reference implementations the benchmarks compare AsBuilt with, behind
// a plain interface so that PCL and Open3D headers stay in their own files.
#pragma once

#include <Eigen/Core>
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

}  // namespace asbuilt::bench
