// Helpers for the scene, scanner and sampler tests (test-only, header-only).
#pragma once

#include <limits>
#include <memory>

#include "core/synth/polygon2d.h"
#include "core/synth/scene.h"

namespace asbuilt::synth::testing {

// Unsigned distance from a local point to the nearest surface of an object.
inline double DistanceToObject(const Scene& scene, int32_t id, const Eigen::Vector3d& local) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : scene.object(id).surfaces) best = std::min(best, s->Distance(local));
  return best;
}

inline int32_t AddSurfaceObject(Scene& scene, ObjectType type, const std::string& name,
                                std::shared_ptr<const Surface> surface, const Material& material = StandardMaterial("concrete")) {
  const int32_t id = scene.AddObject(type, name, material);
  scene.AddSurface(id, std::move(surface));
  return id;
}

// True when the (x, y) of `p` lies inside the face's polygon (projected on
// the ground) at least `margin` from its boundary.
inline bool InsideFootprint(const FaceTruth& face, const Eigen::Vector3d& p, double margin) {
  Ring2d ring;
  for (const auto& v : face.vertices) ring.emplace_back(v.x(), v.y());
  const Eigen::Vector2d q(p.x(), p.y());
  return RingContains(ring, q) && DistanceToRingBoundary(ring, q) > margin;
}

inline int PartId(const PointCloud& cloud, size_t i) {
  return static_cast<int>(cloud.FindField("part_id")->Get(i));
}

}  // namespace asbuilt::synth::testing
