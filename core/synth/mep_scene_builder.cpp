#include "core/synth/mep_scene_builder.h"

#include <memory>

#include "core/bim/mep_component_geometry.h"
#include "core/synth/cone_surface.h"
#include "core/synth/cylinder_surface.h"
#include "core/synth/prism_object.h"
#include "core/synth/sections.h"
#include "core/synth/torus_surface.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

ObjectType ObjectTypeOf(const bim::DesignComponent& c) {
  switch (c.fitting) {
    case bim::FittingKind::kElbow: return ObjectType::kElbow;
    case bim::FittingKind::kTee: return ObjectType::kTee;
    case bim::FittingKind::kReducer: return ObjectType::kReducer;
    default: return ObjectType::kPipe;
  }
}

ObjectType ObjectTypeOf(bim::StructureKind k) {
  switch (k) {
    case bim::StructureKind::kWall: return ObjectType::kWall;
    case bim::StructureKind::kColumn: return ObjectType::kColumn;
    case bim::StructureKind::kBeam: return ObjectType::kBeam;
    case bim::StructureKind::kSlab: return ObjectType::kFloor;
    case bim::StructureKind::kOther: return ObjectType::kSupport;
  }
  return ObjectType::kClutter;
}

// A box element as a prism: extruded along its third axis, section in its
// first two (RectangleSection spans v in [0, h], hence the base offset).
PrismPlacement BoxPlacement(const bim::StructuralElement& e) {
  const Vector3d ax = e.axes.col(0), ay = e.axes.col(1), az = e.axes.col(2);
  return {RectangleSection(2 * e.half_extents.x(), 2 * e.half_extents.y()),
          e.centre - e.half_extents.z() * az - e.half_extents.y() * ay, az, ax, 2 * e.half_extents.z()};
}

Ring2d CentredRectangle(double w, double h) {
  return {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
}

Result<std::vector<std::shared_ptr<const Surface>>> SurfacesOf(const bim::ComponentSolids& solids) {
  std::vector<std::shared_ptr<const Surface>> out;
  for (const auto& s : solids.straights) {
    const Vector3d axis = s.end - s.start;
    if (s.section.shape == bim::SectionShape::kRound) {
      auto c = CylinderSurface::Create(s.start, axis.normalized(), s.section.radius, axis.norm());
      if (!c) return c.error();
      out.push_back(std::make_shared<CylinderSurface>(std::move(c).value()));
    } else {
      auto p = PrismSurface::Create(CentredRectangle(s.section.width, s.section.height), s.start, axis.normalized(),
                                    s.width_axis, axis.norm());
      if (!p) return p.error();
      out.push_back(std::make_shared<PrismSurface>(std::move(p).value()));
    }
  }
  for (const auto& b : solids.bends) {
    auto t = TorusSurface::Create(b.centre, (b.start - b.centre).normalized(), b.axis, b.bend_radius, b.tube_radius,
                                  b.angle);
    if (!t) return t.error();
    out.push_back(std::make_shared<TorusSurface>(std::move(t).value()));
  }
  for (const auto& f : solids.frustums) {
    const Vector3d axis = f.end - f.start;
    auto c = ConeSurface::Create(f.start, axis.normalized(), axis.norm(), f.radius_start, f.radius_end);
    if (!c) return c.error();
    out.push_back(std::make_shared<ConeSurface>(std::move(c).value()));
  }
  return out;
}

Material ComponentMaterial(const MepAsBuiltComponent& c) {
  if (c.geometry.section.shape == bim::SectionShape::kRectangular) return StandardMaterial("galvanised_steel");
  static const char* kPipes[] = {"painted_steel", "galvanised_steel", "insulation_jacket"};
  return StandardMaterial(kPipes[static_cast<size_t>(c.run + 1) % 3]);
}

Error Internal(const std::string& what, const Error& e) {
  return MakeError(ErrorCode::kInternal, "mep ceiling scene: " + what + ": " + e.message);
}

}  // namespace

bim::ScanClass ScanClassOf(const bim::DesignComponent& c) {
  switch (c.fitting) {
    case bim::FittingKind::kElbow: return bim::ScanClass::kElbow;
    case bim::FittingKind::kTee: return bim::ScanClass::kTee;
    case bim::FittingKind::kReducer: return bim::ScanClass::kReducer;
    case bim::FittingKind::kOther: return bim::ScanClass::kOther;
    case bim::FittingKind::kNone: break;
  }
  return c.section.shape == bim::SectionShape::kRectangular ? bim::ScanClass::kDuct : bim::ScanClass::kPipe;
}

Result<Scene> BuildMepScene(const MepLayout& layout, const MepAsBuilt& as_built, const Vector3d& origin, uint64_t seed,
                            MepSceneIds& ids) {
  Scene scene("mep-ceiling", seed, origin);
  scene.set_ground_z(0.0);
  const auto add_box = [&](const bim::StructuralElement& e, const std::string& name, const Material& m,
                           bim::ScanClass cls) -> Status {
    auto id = AddPrismObject(scene, ObjectTypeOf(e.kind), name, m, BoxPlacement(e));
    if (!id) return Internal(name, id.error());
    ids.object_class.push_back(cls);
    return Status::Ok();
  };
  for (size_t i = 0; i < layout.design.structure.size(); ++i) {
    const auto& e = layout.design.structure[i];
    const Material m = StandardMaterial(e.kind == bim::StructureKind::kWall ? "plaster" : "concrete");
    if (Status s = add_box(e, "structure " + std::to_string(i), m, bim::ScanClass::kStructure); !s) return s.error();
  }
  ids.component_object.assign(as_built.components.size(), -1);
  for (size_t i = 0; i < as_built.components.size(); ++i) {
    const MepAsBuiltComponent& c = as_built.components[i];
    if (c.status == MepTruthStatus::kMissing) continue;
    auto solids = bim::SolidsOf(c.geometry);
    if (!solids) return Internal("component " + std::to_string(i), solids.error());
    auto surfaces = SurfacesOf(*solids);
    if (!surfaces) return Internal("component " + std::to_string(i), surfaces.error());
    const int32_t id = scene.AddObject(ObjectTypeOf(c.geometry), c.geometry.name, ComponentMaterial(c));
    for (auto& s : *surfaces) scene.AddSurface(id, std::move(s));
    ids.component_object[i] = id;
    ids.object_class.push_back(ScanClassOf(c.geometry));
  }
  for (size_t i = 0; i < as_built.hangers.size(); ++i) {
    if (Status s = add_box(as_built.hangers[i], "hanger " + std::to_string(i), StandardMaterial("galvanised_steel"),
                           bim::ScanClass::kOther);
        !s) {
      return s.error();
    }
  }
  for (size_t i = 0; i < layout.clutter.size(); ++i) {
    if (Status s = add_box(layout.clutter[i], "clutter " + std::to_string(i), StandardMaterial("pvc"),
                           bim::ScanClass::kOther);
        !s) {
      return s.error();
    }
  }
  scene.Finalize();
  return scene;
}

}  // namespace asbuilt::synth
