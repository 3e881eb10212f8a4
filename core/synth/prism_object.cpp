#include "core/synth/prism_object.h"

#include <cmath>
#include <memory>

namespace asbuilt::synth {

namespace {
bool OnGround(const PolygonSurface& face, double ground_z) {
  if (face.normal().z() > -0.999) return false;
  for (const auto& v : face.vertices()) {
    if (std::abs(v.z() - ground_z) > 1e-6) return false;
  }
  return true;
}
}  // namespace

void FillPrismTruth(const PrismSurface& prism, double ground_z, ObjectTruth& truth) {
  const auto& faces = prism.faces();
  const size_t n = prism.section().size();
  truth.prism = PrismTruth{prism.base(), prism.axis(), prism.u_axis(), prism.length(), prism.section()};
  truth.faces.clear();
  for (size_t part = 0; part < faces.size(); ++part) {
    FaceTruth f;
    f.id = static_cast<int>(part);
    f.name = part == 0 ? "start_cap" : part == 1 ? "end_cap" : "side_" + std::to_string(part - 2);
    f.normal = faces[part].normal();
    f.d = faces[part].offset();
    f.on_ground = OnGround(faces[part], ground_z);
    if (f.on_ground) f.name = "bottom";
    f.vertices = faces[part].vertices();
    truth.faces.push_back(std::move(f));
  }
  truth.edges.clear();
  truth.corners.clear();
  const double length = prism.length();
  for (size_t i = 0; i < n; ++i) {
    const int side = static_cast<int>(2 + i);
    const int previous_side = static_cast<int>(2 + (i + n - 1) % n);
    const bool reflex = IsReflexVertex(prism.section(), i);
    // Lateral edge at section vertex i, between the sides meeting there.
    truth.edges.push_back({{previous_side, side}, prism.SectionPoint(i, 0.0), prism.SectionPoint(i, length), reflex});
    // Cap edges of side i.
    const size_t j = (i + 1) % n;
    truth.edges.push_back({{0, side}, prism.SectionPoint(i, 0.0), prism.SectionPoint(j, 0.0), false});
    truth.edges.push_back({{1, side}, prism.SectionPoint(i, length), prism.SectionPoint(j, length), false});
    truth.corners.push_back({{0, previous_side, side}, prism.SectionPoint(i, 0.0), reflex});
    truth.corners.push_back({{1, previous_side, side}, prism.SectionPoint(i, length), reflex});
  }
}

Result<int32_t> AddPrismObject(Scene& scene, ObjectType type, std::string name, const Material& material,
                               const PrismPlacement& placement) {
  auto prism = PrismSurface::Create(placement.section, placement.base, placement.axis, placement.u_axis,
                                    placement.length);
  if (!prism.ok()) return MakeError(prism.error().code, name + ": " + prism.error().message);
  const int32_t id = scene.AddObject(type, std::move(name), material);
  FillPrismTruth(*prism, scene.ground_z(), scene.object(id).truth);
  scene.AddSurface(id, std::make_shared<PrismSurface>(std::move(prism).value()));
  return id;
}

}  // namespace asbuilt::synth
