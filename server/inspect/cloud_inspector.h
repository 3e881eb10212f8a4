// DatasetMetadata of a point-cloud file: format, point count, bounds in the
// file's own (possibly georeferenced) coordinates, attribute names, CRS and
// an estimated spacing.
//
// The whole cloud is read with core/io's ReadPointCloud (the same reader and
// options a job uses later, so a file accepted here reads there too): PLY
// and PCD headers carry no bounds and LAS header bounds are written by other
// software and may be stale, so only the points give exact ones.
#pragma once

#include <cstddef>
#include <filesystem>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::v1 {
class DatasetMetadata;
}

namespace asbuilt::inspect {

// Largest number of points the spacing estimate builds its k-d tree on.
inline constexpr size_t kMaxSpacingSamplePoints = 200000;

// Coordinates beyond this many metres from 0 count as georeferenced.
inline constexpr double kGeoreferencedThresholdM = 10000.0;

Result<v1::DatasetMetadata> InspectPointCloud(const std::filesystem::path& file,
                                              const Progress& progress = {});

// Spacing (1/sqrt(areal density), the pitch of a grid; see
// core/geometry/cloud_statistics.h) of `cloud`. Clouds larger than
// `max_points` are measured on a uniform random subsample of max_points
// points (fixed seed: the same file gives the same value) and the result is
// scaled by sqrt(max_points / size): thinning a surface sample by a factor
// f lowers its areal density by f. 0 when the cloud has fewer than 20
// points or all of them coincide (not measured, as the API documents).
Result<double> EstimateSampledSpacing(const PointCloud& cloud,
                                      size_t max_points = kMaxSpacingSamplePoints,
                                      const Progress& progress = {});

}  // namespace asbuilt::inspect
