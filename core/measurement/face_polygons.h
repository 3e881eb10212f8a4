// The boundary polygon of each face of a measurement tree, for solid-ish
// outputs (component.ifc): a face's edges chained end to end; where the
// chain breaks (open edges down to an unseen face) it is closed by a straight
// segment between the loose ends, so a face seen down to the ground ends
// there. Counter-clockwise about the face's outward normal.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/measurement/measurement_tree.h"

namespace asbuilt {

struct FacePolygon {
  int plane = 0;
  std::vector<Eigen::Vector3d> vertices;  // global
  bool closed_by_gap = false;             // a straight segment closes the chain
};

// Faces with at least 2 edges; others are left out.
std::vector<FacePolygon> FacePolygons(const MeasurementTree& tree);

}  // namespace asbuilt
