// Extent and trimming (step 7 of issue 4): the infinite fitted cylinder is
// cut to the projections of its inliers on the axis, split where the inliers
// leave a gap longer than gap_threshold_m, and pieces shorter than
// min_segment_length_m are dropped.
//
// Robust to stray inliers: the axis is cut into slices and a slice counts as
// occupied only with min_points_per_slice inliers, so a lone point far along
// the axis (a ghost return that happens to lie on the surface) neither
// extends a segment nor bridges a gap. Segment ends are the extreme inlier
// projections inside the first and last occupied slices, less end points
// separated from the rest by more than ten mean spacings (and 1 cm).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/fitting/cylinder.h"

namespace asbuilt {

inline constexpr double kDefaultGapThresholdM = 0.3;
inline constexpr double kDefaultMinSegmentLengthM = 0.05;

struct TrimOptions {
  double gap_threshold_m = kDefaultGapThresholdM;          // (0, 100]
  double min_segment_length_m = kDefaultMinSegmentLengthM;  // [0, 100]
  // Slice length along the axis; 0 = min(7.5 cm, gap / 4). At most the gap.
  double slice_length_m = 0.0;
  // Inliers a slice needs to count; 0 = a twentieth of the median occupied
  // slice's count, at least 3 (the far end of a small pipe seen from afar
  // has a tenth of the density near the scanner and must still count).
  uint32_t min_points_per_slice = 0;
};

struct TrimmedSegment {
  PipeSegment segment;            // start < end, along segment.cylinder.direction
  std::vector<uint32_t> inliers;  // the inliers projecting into [start, end], ascending
};

// Segments in ascending axis order; empty when no piece is long enough.
// Errors: kInvalidArgument naming the field (absurd options, a cylinder that
// is not finite or has a zero direction), kInvalidData for no inliers, an
// index outside the cloud or a non-finite point.
Result<std::vector<TrimmedSegment>> TrimCylinder(const PointCloud& cloud, std::span<const uint32_t> inliers,
                                                 const Cylinder& cylinder, const TrimOptions& options = {});

}  // namespace asbuilt
