// The dimensions of a measured component (issue 5, step 4), each with the
// standard deviation propagated from the plane fits (uncertainty.h):
//
//  * edge lengths: each edge of the tree, corner to corner (an open edge is
//    a lower bound, flagged);
//  * face distances: planes within parallel_tolerance_deg of parallel: the
//    mean of either centroid's distance to the other plane; `opposite` when
//    their outward normals are opposed (a thickness, width or length),
//    otherwise a step between faces facing the same way (ledge to top);
//  * angles: the interior angle between the two faces of each line;
//  * the overall length, width and height: extents of the edges' end points
//    along the longest edge's horizontal direction, across it, and above
//    the ground plane when one is known (else along the up axis).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement/measurement_tree.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt {

enum class DimensionKind { kEdgeLength, kFaceDistance, kAngle };
std::string_view DimensionKindName(DimensionKind kind);  // "edge_length", "face_distance", "angle"

struct Dimension {
  std::string name;  // "edge {1,4}", "faces 2|5", "angle {1,4}", "overall length"
  DimensionKind kind = DimensionKind::kEdgeLength;
  double value = 0.0;        // m, or degrees for angles
  double uncertainty = 0.0;  // one standard deviation, same unit
  std::vector<int> planes;   // the planes it is measured between
  std::optional<LineId> line;  // edges and angles
  std::optional<size_t> edge;  // edge lengths: index into tree.edges()
  bool open = false;           // an open edge's length is a lower bound
  bool opposite = false;       // face distances: outward normals opposed
  bool overall = false;        // the overall length/width/height
};

struct DimensionOptions {
  double parallel_tolerance_deg = 2.0;  // (0, 45]
  std::optional<PlaneFit> ground;       // tree's local frame, normal up
};

std::vector<Dimension> ComputeDimensions(const MeasurementTree& tree, const DimensionOptions& options = {});

// An edge's end points recomputed from (perturbed) planes: corners from
// their three planes, open ends as the fixed point projected on the line.
Eigen::Vector3d EdgeEndPoint(std::span<const PlaneFit> planes, const LineId& line,
                             const std::optional<CornerId>& corner, const Eigen::Vector3d& fixed);

}  // namespace asbuilt
