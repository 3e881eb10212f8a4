#include "core/synth/precast_truth_edges.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/synth/scan_result.h"

namespace asbuilt::synth {

namespace {

bool HasFaces(const CornerTruth& c, int a, int b) {
  return std::count(c.faces.begin(), c.faces.end(), a) > 0 && std::count(c.faces.begin(), c.faces.end(), b) > 0;
}

}  // namespace

std::map<int, uint64_t> FacePointCounts(const PointCloud& cloud, int32_t object_id) {
  std::map<int, uint64_t> counts;
  const ScalarField* part = cloud.FindField(kPartIdField);
  if (!part || !cloud.has_object_ids()) return counts;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.object_ids()[i] != object_id) continue;
    const auto id = static_cast<int>(std::lround(part->Get(i)));
    if (id >= 0 && id < 100) ++counts[id];  // surface 0: the prism
  }
  return counts;
}

VisibleTopology VisibleTopologyOf(const ObjectTruth& object, const std::map<int, uint64_t>& face_points,
                                  uint64_t min_face_points) {
  VisibleTopology v;
  std::set<int> seen;
  for (const auto& f : object.faces) {
    auto it = face_points.find(f.id);
    if (it != face_points.end() && it->second >= min_face_points) seen.insert(f.id);
  }
  v.faces.assign(seen.begin(), seen.end());
  auto visible = [&](const CornerTruth& c) {
    return seen.count(c.faces[0]) && seen.count(c.faces[1]) && seen.count(c.faces[2]);
  };
  for (const auto& c : object.corners) {
    if (visible(c)) v.corners.push_back(c);
  }
  for (const auto& e : object.edges) {
    if (!seen.count(e.faces[0]) || !seen.count(e.faces[1])) continue;
    int ends = 0;
    for (const auto& c : object.corners) {
      if (HasFaces(c, e.faces[0], e.faces[1]) && visible(c)) ++ends;
    }
    (ends >= 2 ? v.closed_edges : v.open_edges).push_back(e);
  }
  return v;
}

}  // namespace asbuilt::synth
