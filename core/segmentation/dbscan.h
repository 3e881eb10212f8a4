// DBSCAN (Ester et al. 1996), exact and parallel, for clouds of tens of
// millions of points.
//
// A point is a core point when at least min_points points (itself included,
// as in Open3D's cluster_dbscan and scikit-learn) lie within eps of it. Core
// points within eps of each other are in one cluster; a non-core point
// within eps of a core point is a border point of the cluster of its nearest
// such core point (ties: the lower point index), so the result does not
// depend on the visiting order, unlike Open3D's, where a border point joins
// whichever cluster reaches it first; everything else is noise.
//
// The method is the grid one (Gunawan 2013; de Berg et al. 2019): cells of
// side eps / sqrt(3) (dbscan_grid.h), so a cell of min_points points is all
// core without a distance test and cells, not points, are merged, with a
// lock-free union-find that any thread may update. Memory is about 40 bytes
// a point (Open3D keeps every point's neighbour list: ~1.2 kB a point at
// 300 neighbours). The labels do not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt {

struct DbscanOptions {
  double eps = 0.1;             // m; (0, 100]
  size_t min_points = 10;       // neighbours within eps (itself included) of a core point; 1..10000
  size_t min_cluster_size = 1;  // smaller clusters become noise; >= 1
  int threads = 0;              // 0 = all cores; the labels do not depend on it
};

struct DbscanResult {
  std::vector<int32_t> labels;         // per point: cluster index, -1 = noise
  std::vector<uint64_t> cluster_sizes;  // points a cluster; largest first (ties: lowest point index first)
  uint64_t core_points = 0;
  uint64_t noise_points = 0;          // label -1, the points of dropped clusters included
  uint64_t dropped_clusters = 0;      // smaller than min_cluster_size
};

// Checks the options (names the bad field).
Status ValidateDbscanOptions(const DbscanOptions& options);

// kInvalidArgument for a bad option or an eps too small for the extent
// (more than 2^21 cells an axis), kInvalidData for a non-finite point or
// 2^32 points or more, kCancelled. No points give an empty result.
Result<DbscanResult> ClusterDbscan(std::span<const Eigen::Vector3f> points, const DbscanOptions& options,
                                   const Progress& progress = {});

}  // namespace asbuilt
