// Several picks on one pipe give one pipe (step 5 of issue 4).
//
// Each pick brings its section (a circle: centre, axis direction from the
// Gauss map, radius) and the indices of its neighbour band. The common
// axis runs through the section centres (their principal line when they
// are spread along the pipe, else through their centroid along the
// Gauss-map direction of all bands' normals, Σ n nᵀ's smallest
// eigenvector), the common radius is the median of the picks' radii
// measured again around that axis (the median distance of each band's
// points from it: a section seen over a short arc can be far off in radius
// while its points lie on the pipe).
// Picks that cannot be one straight pipe give a verdict that names the
// problem instead of a cylinder:
//   "refused: picks disagree on the axis direction (pick 2 is 31.0 deg off)"
//   "refused: picks on different pipes (pick 1's section centre is 0.210 m from the common axis)"
//   "refused: picks are not on one straight pipe (their centres' line is 14.0 deg off the axis)"
//   "refused: picks on different pipes (radii 57.1 and 84.2 mm)"
// Then the pipe is grown along the axis (region points within a gate of
// the cylinder whose axial projections connect to a pick's section centre
// without a gap longer than gap_threshold_m, 1.5 m by default) and refined
// over those points with RefineCylinder; grow and refine run three times,
// so later growth uses the refined cylinder. See
// docs/algorithms-fitting-pipes.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/cylinder_refine.h"
#include "core/fitting/fit_verdict.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct PickSection {
  Cylinder section;            // point = section centre, direction = the pick's axis, radius
  std::vector<uint32_t> band;  // cloud indices of the pick's neighbour band
};

struct MultiPickOptions {
  // Largest distance of a section centre from the common axis; 0 = max(0.5 r, 2 cm).
  double axis_tolerance_m = 0.0;
  // Largest |section radius - common radius|; 0 = max(0.15 r, 5 mm).
  double radius_tolerance_m = 0.0;
  // Largest angle between a pick's axis (or the centres' line) and the Gauss-map axis.
  double max_angle_deg = 15.0;
  // Largest angle between the line through spread-out section centres and
  // the Gauss-map axis (the centres are mm-accurate, their line is better
  // than any one pick's axis).
  double max_line_angle_deg = 5.0;
  // Growth gate around the surface; 0 = max(3 x the bands' noise, 5 mm).
  double grow_distance_m = 0.0;
  // Growing: inliers further apart along the axis than this are not
  // connected. Longer than the trimming gap (FitPipesParams.gap_threshold)
  // on purpose: a column or a cabinet in front of a pipe shadows more than
  // 0.3 m of it, and the pipe beyond the shadow is still the same pipe
  // (trimming then reports it as a second segment).
  double gap_threshold_m = 1.5;
  CylinderRefineOptions refine;
};

struct MultiPickPipe {
  FitVerdict verdict;        // confident, or why not
  Cylinder initial;          // common axis and radius before refinement (set once the picks agree)
  CylinderFit fit;           // the refined pipe; valid only when verdict.confident
  std::vector<uint32_t> grown;  // candidates the last refinement ran over
  // Picks left out (tree form only): when the picks disagree, each is grown
  // alone, the pipe with the most inliers wins and the picks it does not
  // explain are left out, named here ("pick 1 left out: ...").
  std::string note;
};

// `region`: the candidate points (e.g. the region-growing segment the picks
// lie in); empty = the whole cloud.
// Errors: kInvalidArgument naming the field (no picks, a non-finite or zero
// section, absurd options), kInvalidData (a band index outside the cloud).
// Geometric failures (picks inconsistent, too few inliers, degenerate fit)
// are a verdict, not an error.
Result<MultiPickPipe> FitMultiPickPipe(const PointCloud& cloud, std::span<const PickSection> picks,
                                       std::span<const uint32_t> region, const MultiPickOptions& options = {});

// The same without a region: the growth follows the axis through `tree`
// (built on cloud.positions(); kInvalidArgument otherwise), taking the
// points within the gate of the cylinder's surface found by ball queries
// stepped along the axis from the picks outwards until a gap longer than
// gap_threshold_m. The cost follows the pipe's own points, not the cloud's
// (the region form scans its whole region every round), and a pipe that a
// coarse segmentation split into several regions is still grown whole.
// Picks that disagree (a section seen over a short arc that took another
// surface's points) do not refuse the pipe when another pick explains the
// data better: see MultiPickPipe::note.
Result<MultiPickPipe> FitMultiPickPipe(const PointCloud& cloud, const KdTree& tree, std::span<const PickSection> picks,
                                       const MultiPickOptions& options = {});

}  // namespace asbuilt
