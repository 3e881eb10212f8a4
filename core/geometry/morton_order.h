// Spatial (Morton / Z-order) sorting of a cloud. Neighbours in space become
// neighbours in memory, which makes k-d tree queries and per-point loops far
// more cache-friendly (measured: Open3D normals 3.1x, PCL normals + region
// growing 1.6x faster on 5M points, same results). Clouds are stored sorted
// on ingest; original_index() keeps the way back to the file's order.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/progress.h"

namespace asbuilt {

// 63-bit Morton code of each point, quantised over the cloud's bounds
// (21 bits an axis).
std::vector<uint64_t> MortonCodes(const PointCloud& cloud);

// The permutation that sorts the cloud by Morton code (stable).
std::vector<uint32_t> MortonOrder(const PointCloud& cloud);

// Reorders every channel of the cloud by Morton code. original_index() is
// set to the file index of each point (composed with any earlier order).
Status SortMorton(PointCloud& cloud, const Progress& progress = {});

}  // namespace asbuilt
