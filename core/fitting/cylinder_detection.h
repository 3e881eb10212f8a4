// Automatic mode of issue 4 (step 8): every cylinder in a cloud or region,
// without picks.
//
// Efficient RANSAC in the manner of Schnabel, Wahl and Klein (2007):
// candidates are drawn from minimal sets of oriented points taken close
// together (a seed point, then two points near it at one of several
// neighbourhood sizes): a cylinder from two oriented points, a plane from
// three, each checked on the third point. A candidate's score is the number
// of points, in a neighbourhood of its seed, within distance_threshold of
// the shape with a normal within normal_threshold_deg of the shape's
// (estimated on an evenly spread subset when the cloud is large).
// Candidates are kept between rounds and rescored lazily when points they
// counted have been claimed. The best one is extracted once the chance that
// a better one has not been drawn yet is below `miss_probability`: its
// compatible points over the whole cloud, the largest connected piece of
// them on its surface, refined in Ceres (cylinder_refine.h) and grown again
// along the refined axis. Planes compete with cylinders (walls, floors and
// steel faces are claimed by planes, so they never turn into cylinders of
// large radius) but are not returned. A cylinder that fails the checks
// (radius range, too short, too few points, too little of its
// circumference seen, its axis bending along it as on an elbow, its radius
// changing along it as on a reducer) is dropped and its points are not
// seeded again. Then coaxial pieces of one pipe are merged and refitted on
// their union (auto_cylinder_merge.h) and each cylinder is trimmed to its
// inliers (pipe_trimming.h).
//
// Deterministic: the same cloud, region, options and seed give the same
// cylinders, for any thread count (candidates are numbered and each draws
// from its own counter-based stream). Coordinates are the cloud's local
// ones (cylinder.h). See docs/algorithms-fitting-auto.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/fit_verdict.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct CylinderDetectionOptions {
  // Radius range of the cylinders sought (m). 0 = derived: min_radius_m =
  // max(spacing, 5 mm) (the median spacing: a pipe near the scanner is
  // sampled finer; fewer points across cannot tell a radius),
  // max_radius_m = 0.7 m (NPS 48 is 0.61 m). Within (0, 5] m, min < max.
  double min_radius_m = 0.0;
  double max_radius_m = 0.0;
  // Points a shape needs; 0 = derived: max(200, 2.5 m / spacing), the
  // points of about 0.5 m of a small pipe seen from one side. >= 12.
  uint32_t min_inliers = 0;
  // Largest distance of a compatible point from the shape's surface (m);
  // 0 = derived: max(3 x noise, 1 mm) from the CloudScale. (0, 0.5].
  double distance_threshold_m = 0.0;
  // Largest angle between a compatible point's normal and the shape's
  // normal there (sign ignored), degrees, (0, 90). PCA normals of a small
  // pipe are a few degrees off, hence the generous default.
  double normal_threshold_deg = 20.0;
  // Cell size of the surface connectivity bitmap (m); 0 = derived:
  // max(4 x spacing, 2 x distance threshold). [0, 1].
  double connectivity_m = 0.0;
  // Chance of overlooking the best shape when extracting a candidate (and
  // of overlooking a shape of min_inliers points when stopping). (0, 0.5].
  double miss_probability = 0.01;
  // Shortest cylinder kept, m; 0 = derived: max(0.1 m, the diameter). [0, 100].
  double min_length_m = 0.0;
  // Least angular coverage of the inliers around the axis, degrees [0, 360]:
  // a strip of a wall fits a cylinder of large radius over a few degrees.
  double min_arc_deg = 30.0;
  // Coverage below which a kept cylinder is flagged rather than confident.
  double confident_arc_deg = 90.0;
  // Largest angle between the axes of the first and last thirds of a
  // cylinder's inliers (Gauss map of their normals), degrees (0, 90]: an
  // elbow bends, a straight pipe does not.
  double max_bend_deg = 6.0;
  // Coaxial pieces further apart than this along the axis stay separate (m), [0, 100].
  double max_merge_gap_m = 1.5;
  // Trimming (pipe_trimming.h): a cylinder's inliers are cut at gaps longer
  // than this (m), giving DetectedCylinder::segments. (0, 100].
  double gap_threshold_m = 0.3;
  uint64_t seed = 1;
  uint32_t max_cylinders = 1000;      // stop after this many, [1, 100000]
  uint32_t max_candidates = 2000000;  // candidates drawn at most, [1000, 10^8]
  int threads = 0;                    // 0 = all cores; the result does not depend on it
};

struct DetectedCylinder {
  Cylinder cylinder;               // refined; point = projection of the inliers' centroid
  double start_t = 0.0, end_t = 0.0;  // extent along cylinder.direction from cylinder.point
  std::vector<PipeSegment> segments;  // the extent split at gaps > gap_threshold_m, ascending
  std::vector<uint32_t> inliers;   // cloud indices, ascending
  double rms = 0.0;                // of the inliers' surface distances (m)
  double max_deviation = 0.0;      // largest |surface distance| of an inlier (m)
  double arc_deg = 0.0;            // angular coverage around the axis
  FitVerdict verdict;              // confident, or "flagged: ..." with the reason
};

struct CylinderDetectionReport {
  size_t candidates = 0;          // candidates drawn
  size_t planes = 0;              // planes extracted (not returned)
  size_t rejected = 0;            // extracted cylinders dropped by the checks
  size_t merged = 0;              // pieces merged into another one
  size_t plane_rejected = 0;      // extracted planes dropped by the checks
  size_t normals_reestimated = 0;   // points whose normal was re-estimated (auto_normals.h)
  double normals_seconds = 0.0;
  double sampling_seconds = 0.0;  // drawing and scoring candidates
  double extraction_seconds = 0.0;  // extracting, refining and checking shapes (planes included)
  double plane_extraction_seconds = 0.0;  // of which planes
  double finishing_seconds = 0.0;   // merging and trimming
  double distance_threshold_m = 0.0, min_radius_m = 0.0, max_radius_m = 0.0;  // as used
  uint32_t min_inliers = 0;
};

// `tree` is built on cloud.positions(). `region`: the points to search
// (cloud indices), empty = the whole cloud. The cloud's normals are used
// where it has them (PrepareSurfaces) and its curvature says the point is
// on a flat patch; elsewhere they are re-estimated (auto_normals.h). Cylinders are ordered by
// inlier count, largest first, and claim disjoint inliers.
// Errors: kInvalidArgument naming the field for an absurd option or a scale
// whose spacing/noise is not finite and positive (noise may be 0), or a
// tree of another size; kInvalidData for an empty cloud, a region index
// outside the cloud or a non-finite point in the region; kCancelled. A
// region with no cylinder (a plane, too few points) gives an empty list.
Result<std::vector<DetectedCylinder>> DetectCylinders(const PointCloud& cloud, const KdTree& tree,
                                                      const CloudScale& scale, std::span<const uint32_t> region = {},
                                                      const CylinderDetectionOptions& options = {},
                                                      const Progress& progress = {},
                                                      CylinderDetectionReport* report = nullptr);

}  // namespace asbuilt
