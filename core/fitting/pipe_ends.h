// Where a straight pipe ends (step 7 of issue 4, after TrimCylinder).
// Checks 1 and 3 below come first, then 2.
//
// Growing along the axis bridges shadows up to 1.5 m, so it also runs on
// through a flange joint into the next pipe of the line, and trimming to the
// inliers lets an end run tens of mm into an elbow or a reducer, whose
// surface leaves the cylinder slowly. Two checks on the scan around the
// fitted cylinder fix both:
//  1. Joints: a ring of points just outside the surface (a flange's faces
//     and rim, a hub), spread radially and seen over most of the angular
//     sectors in which the pipe itself is seen, cuts the extent there. A
//     beam or a pipe shoe under the pipe covers a narrow sector and does not
//     cut; sectors with such points along much of the pipe (a wall behind
//     it, a pipe beside it) do not count. Only the pieces holding a pick
//     are kept: the pipe the user clicked.
//  2. Departures: near each end, slice centres (circle of the fitted radius
//     through the slice's points) and slice radii are followed outwards;
//     where they start to leave the axis (an elbow bends away: the offset
//     grows with the square of the distance; a reducer or a weld-neck hub
//     tapers: the radius grows linearly), the end moves back to the fitted
//     start of that departure. An end is only ever moved inwards.
//  3. Tees: an equal tee's run continues the cylinder at the same radius,
//     so where it starts is not on the surface. Its branch is
//     (core/fitting/tee_branch.h); the run, the branch axis +- the tee's
//     centre-to-end C (ASME B16.9, core/catalog/fitting_dimensions.h), is
//     cut out.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/pipe_trimming.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

enum class PipeEndKind {
  kOpen,       // the inliers end (a cut pipe, a shadow, the edge of the scan)
  kJoint,      // a ring of foreign points across the axis (a flange)
  kDeparture,  // the surface leaves the cylinder (an elbow, a reducer, a hub)
  kTee,        // a tee's run: the branch's axis +- the tee's centre-to-end (ASME B16.9)
};

const char* PipeEndKindName(PipeEndKind kind);  // "open", "joint", "departure", "tee"

struct PipeEndOptions {
  bool cut_at_joints = true;
  bool cut_at_tees = true;
  bool refine_departures = true;
  // A joint ring: its points must cover this fraction of the angular
  // sectors (10 deg each) in which the pipe itself is seen.
  double ring_sector_fraction = 0.5;
};

struct PipeEnds {
  std::vector<TrimmedSegment> segments;               // ascending along the axis
  std::vector<std::array<PipeEndKind, 2>> end_kinds;  // per segment: start, end
  int joints_cut = 0;                                 // rings that cut the grown extent
  int tees_cut = 0;                                   // tee runs cut out of it
  int ends_moved = 0;                                 // ends moved back by a departure
};

// `inliers`: the fitted cylinder's inliers (local coordinates, as
// `cylinder`); `picks`: the user's picks (local), whose pieces are kept
// (none: every piece). `tree` is built on cloud.positions(); `scale` is
// the cloud's measured spacing and noise. Uses cloud.normals(), when
// present, to keep other surfaces out of the departure check. Errors: as TrimCylinder, and
// kInvalidArgument for a tree of another cloud or a non-finite scale.
Result<PipeEnds> TrimPipeEnds(const PointCloud& cloud, const KdTree& tree, const CloudScale& scale,
                              std::span<const uint32_t> inliers, const Cylinder& cylinder,
                              std::span<const Eigen::Vector3d> picks, const TrimOptions& trim = {},
                              const PipeEndOptions& options = {});

}  // namespace asbuilt
