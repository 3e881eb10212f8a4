// A robust start for the section circle (step 4) on scans: the band of a
// pick on a rack also holds the neighbouring pipe, the wall behind, a beam
// and mixed pixels, so a least-squares (Kasa) start over the whole band is
// pulled off the pipe and Ceres then converges to the wrong circle. Here a
// circle is hypothesised through the pick and two band points (MSAC:
// truncated squared residuals), and a band point counts only if it lies on
// the circle, where normals are given its normal points at the centre, and
// it is connected to the pick along the circle (no gap longer than
// connect_gap): the arc of the pipe the user clicked wins, not a larger
// circle through the pick and the neighbouring pipe. Deterministic for a seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/fitting/section_circle.h"

namespace asbuilt {

struct CircleRansacOptions {
  double inlier_tolerance = 0.0;   // m, |distance - r| counted as on the circle (> 0)
  double min_radius = 0.0;         // m, hypotheses outside [min, max] are skipped
  double max_radius = 0.0;         // m (> min_radius)
  double normal_tolerance_deg = 25.0;  // normal vs radial direction, when normals are given
  double connect_gap = 0.0;        // m of arc; 0 = no connectivity test
  int iterations = 400;            // hypotheses tried
  uint64_t seed = 1;
};

struct CircleRansac {
  Circle2 circle;
  size_t inliers = 0;              // points on the circle (and normal-consistent)
  double arc_deg = 0.0;            // angular extent the inliers cover around the centre
  std::vector<uint32_t> inlier_indices;  // into `points`, the arc through the pick
};

// `normals`: empty, or one 2-D vector per point (the point's normal projected
// to the section plane; zero when it has none or it lies along the axis,
// which then never counts as an inlier). `pick` is the clicked point in the
// same frame. kInvalidArgument for bad options or sizes, kDegenerate when
// fewer than 3 points or no hypothesis has 3 inliers.
Result<CircleRansac> FitCircleRansacThroughPick(std::span<const Eigen::Vector2d> points,
                                                std::span<const Eigen::Vector2d> normals,
                                                const Eigen::Vector2d& pick, const CircleRansacOptions& options);

}  // namespace asbuilt
