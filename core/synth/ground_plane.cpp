#include "core/synth/ground_plane.h"

#include <memory>

#include "core/synth/polygon_surface.h"

namespace asbuilt::synth {

Result<int32_t> AddGroundPlane(Scene& scene, ObjectType type, std::string name, const Material& material,
                               const Eigen::AlignedBox2d& extent) {
  const double z = scene.ground_z();
  const Eigen::Vector2d lo = extent.min(), hi = extent.max();
  auto polygon = PolygonSurface::Create(
      {{lo.x(), lo.y(), z}, {hi.x(), lo.y(), z}, {hi.x(), hi.y(), z}, {lo.x(), hi.y(), z}});
  if (!polygon.ok()) return MakeError(polygon.error().code, name + ": " + polygon.error().message);
  const int32_t id = scene.AddObject(type, std::move(name), material);
  FaceTruth top;
  top.id = 0;
  top.name = "top";
  top.normal = polygon->normal();
  top.d = polygon->offset();
  top.vertices = polygon->vertices();
  scene.object(id).truth.faces.push_back(std::move(top));
  scene.AddSurface(id, std::make_shared<PolygonSurface>(std::move(polygon).value()));
  return id;
}

}  // namespace asbuilt::synth
