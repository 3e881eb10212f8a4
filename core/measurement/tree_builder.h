// Builds the measurement tree from segmented planes (the paper's section
// 2.4.2), with the rules:
//
//  * lines: every pair of planes more than min_line_angle_deg from parallel
//    whose support points (plane_segmentation.h) both come within
//    adjacency_distance of their intersection line along a common stretch
//    of at least 3 bins (bins of adjacency_distance along the line): point
//    proximity, not the plane equations alone, so planes that would meet
//    inside or outside the solid are not adjacent;
//  * normals oriented out of the solid: the two planes of a line must agree
//    on which side is inside (each face lies on the inner side of the other),
//    propagated over the lines; the one free sign is the one that makes the
//    area-weighted faces point away from the component's centre. A line is
//    re-entrant (concave, e.g. where a corbel meets the stem) when a face's
//    outward normal points towards the other face;
//  * corners: triples whose three lines exist (loop detection) and whose
//    three-plane point lies near the support of each of its lines;
//  * edges: the stretches between consecutive corners of a line that its
//    support covers (half of it at least); beyond the last corner (or with
//    none) the edge ends where the support does, and is open.
#pragma once

#include <Eigen/Core>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/measurement/measurement_tree.h"
#include "core/measurement/plane_segmentation.h"

namespace asbuilt {

struct TreeOptions {
  double adjacency_distance = 0.0;  // m; 0 = 3 spacings (>= 3 x the inlier threshold)
  double min_line_angle_deg = 10.0; // planes closer to parallel meet in no line; (0, 90)
};

// `cloud` is the segmented component (its local frame becomes the tree's,
// with origin cloud.origin()). kDegenerate when there are no planes.
Result<MeasurementTree> BuildMeasurementTree(const PointCloud& cloud, const PlaneSegmentation& planes,
                                             const TreeOptions& options = {});

// Geometry the tree's nodes are made of, recomputable from perturbed planes
// (uncertainty.h). The intersection line of two planes, passing nearest `near`.
bool IntersectPlanes(const PlaneFit& a, const PlaneFit& b, const Eigen::Vector3d& near, Eigen::Vector3d& point,
                     Eigen::Vector3d& direction);
// The point of three planes; false when they are close to dependent.
bool IntersectPlanes(const PlaneFit& a, const PlaneFit& b, const PlaneFit& c, Eigen::Vector3d& point);

}  // namespace asbuilt
