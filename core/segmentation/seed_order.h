// The order region growing takes its seeds in: ascending curvature, ties by
// point index, as PCL's RegionGrowing sorts them (PCL's std::sort leaves the
// order of equal curvatures unspecified; the index makes it total, so the
// result does not depend on the sort algorithm or the thread count).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace asbuilt {

// Indices of the points with finite curvature whose `usable` flag is set
// (empty `usable`: every point), in seed order. A stable LSD radix sort on
// the curvature's bits: 5M points in tens of milliseconds.
std::vector<uint32_t> SeedOrder(std::span<const float> curvature, std::span<const uint8_t> usable = {});

}  // namespace asbuilt
