// The cloud the benchmarks run on: a georeferenced pipe rack from the scene
// generator, scanned by the terrestrial scanner simulator from its default
// stations, in scan order (as a scanner's export is), xyz + intensity.
#pragma once

#include <cstdint>
#include <string>

#include "core/cloud/point_cloud.h"

namespace asbuilt::bench {

// At least `points` points (the angular step is chosen to reach it), cut
// to exactly `points`. `georeferenced` puts the scene at 500000, 4000000,
// 100 (files then carry float64 coordinates, which PCL's PointXYZ readers
// cannot map); otherwise at the origin, with float32 files every reader maps.
// Exits with a message if the generator fails.
PointCloud MakeBenchCloud(size_t points, uint64_t seed, bool georeferenced);
std::string BenchSceneDescription(bool georeferenced);

}  // namespace asbuilt::bench
