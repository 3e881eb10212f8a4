// What of a precast component's truth a cloud can measure: the faces with
// enough points (visible), the edges between two visible faces split into
// closed ones (both end corners are corners of three visible faces) and
// open ones (an end corner involves an unseen face, e.g. the bottom resting
// on the ground), and the corners of three visible faces. Tests of the
// measurement tree compare against this.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/synth/ground_truth.h"

namespace asbuilt::synth {

struct VisibleTopology {
  std::vector<int> faces;  // truth face ids
  std::vector<EdgeTruth> closed_edges;
  std::vector<EdgeTruth> open_edges;
  std::vector<CornerTruth> corners;
};

// Points per face of a prism object from the cloud's part_id field
// (kPartIdField; the prism is the object's surface 0, so part = face id).
// Empty when the cloud has no part ids.
std::map<int, uint64_t> FacePointCounts(const PointCloud& cloud, int32_t object_id);

VisibleTopology VisibleTopologyOf(const ObjectTruth& object, const std::map<int, uint64_t>& face_points,
                                  uint64_t min_face_points);

}  // namespace asbuilt::synth
