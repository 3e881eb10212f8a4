#include "core/synth/yard_clutter.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "core/synth/cone_surface.h"
#include "core/synth/cylinder_surface.h"
#include "core/synth/prism_object.h"
#include "core/synth/scene.h"
#include "core/synth/sections.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kNearM = 5.0;  // items stay this close to what was already there

enum class Item { kCrate, kDunnage, kDrum, kCone };

Material Timber() {
  return {"timber", 0.45, {static_cast<uint16_t>(150 * 257), static_cast<uint16_t>(112 * 257), static_cast<uint16_t>(72 * 257)}};
}

// Footprints taken so far (existing objects and placed items), as boxes.
class Layout {
 public:
  Layout(const Scene& scene, double clearance) : clearance_(clearance) {
    for (const SceneObject& o : scene.objects()) {
      if (o.truth.type == ObjectType::kGround || o.truth.type == ObjectType::kFloor) continue;
      Eigen::AlignedBox2d box;
      for (const auto& s : o.surfaces) {
        const Eigen::AlignedBox3d b = s->Bounds();
        box.extend(b.min().head<2>());
        box.extend(b.max().head<2>());
      }
      if (!box.isEmpty()) taken_.push_back(box);
      objects_.extend(box);
    }
    // Scanner stations stay free (a crate over a tripod would blind it).
    for (const Vector3d& station : scene.default_stations()) {
      taken_.emplace_back(station.head<2>() - Vector2d::Constant(0.5), station.head<2>() + Vector2d::Constant(0.5));
    }
  }
  // The box of the objects there before the clutter.
  const Eigen::AlignedBox2d& Occupied() const { return objects_; }
  bool Free(const Vector2d& centre, double radius) const {
    const Eigen::AlignedBox2d mine(centre - Vector2d::Constant(radius + clearance_),
                                   centre + Vector2d::Constant(radius + clearance_));
    for (const auto& box : taken_) {
      if (box.intersects(mine)) return false;
    }
    return true;
  }
  void Take(const Vector2d& centre, double radius) {
    taken_.emplace_back(centre - Vector2d::Constant(radius), centre + Vector2d::Constant(radius));
  }

 private:
  double clearance_;
  std::vector<Eigen::AlignedBox2d> taken_;
  Eigen::AlignedBox2d objects_;  // default-constructed empty
};

Status AddBox(Scene& scene, const std::string& name, const Material& material, const Vector3d& centre, double yaw,
              double length, double width, double height) {
  const Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
  const Vector3d across = Vector3d::UnitZ().cross(along);
  const PrismPlacement placement{RectangleSection(width, height), centre - 0.5 * length * along, along, across, length};
  auto id = AddPrismObject(scene, ObjectType::kClutter, name, material, placement);
  return id.ok() ? Status::Ok() : Status(id.error());
}

Status AddDrum(Scene& scene, const std::string& name, const Vector3d& base, double radius, double height) {
  CylinderCaps caps;
  caps.end = true;  // the lid; the bottom stands on the ground
  auto drum = CylinderSurface::Create(base, Vector3d::UnitZ(), radius, height, caps);
  if (!drum.ok()) return drum.error();
  const int32_t id = scene.AddObject(ObjectType::kClutter, name, StandardMaterial("painted_steel"));
  scene.object(id).truth.cylinder = CylinderTruth{base, Vector3d::UnitZ(), radius, height, "", ""};
  scene.AddSurface(id, std::make_shared<CylinderSurface>(std::move(drum).value()));
  return Status::Ok();
}

Status AddCone(Scene& scene, const std::string& name, const Vector3d& base) {
  auto cone = ConeSurface::Create(base, Vector3d::UnitZ(), 0.7, 0.17, 0.03, false, true);
  if (!cone.ok()) return cone.error();
  const int32_t id = scene.AddObject(ObjectType::kClutter, name, StandardMaterial("yellow_paint"));
  scene.AddSurface(id, std::make_shared<ConeSurface>(std::move(cone).value()));
  return Status::Ok();
}

}  // namespace

Result<int> AddYardClutter(Scene& scene, const Eigen::AlignedBox2d& area, int count, double clearance_m, Rng& rng) {
  if (count < 0 || count > 1000) return MakeError(ErrorCode::kInvalidArgument, "yard clutter: count must be in [0, 1000]");
  if (area.isEmpty() || !area.min().allFinite() || !area.max().allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "yard clutter: area must be a finite, non-empty box");
  }
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    return MakeError(ErrorCode::kInvalidArgument, "yard clutter: clearance_m must be >= 0");
  }
  Layout layout(scene, clearance_m);
  // Near the components, where the photos look.
  Eigen::AlignedBox2d where = area;
  if (const Eigen::AlignedBox2d occupied = layout.Occupied(); !occupied.isEmpty()) {
    where = area.intersection(Eigen::AlignedBox2d(occupied.min() - Vector2d::Constant(kNearM),
                                                  occupied.max() + Vector2d::Constant(kNearM)));
    if (where.isEmpty()) where = area;
  }
  const double z = scene.ground_z();
  int placed = 0;
  for (int i = 0; i < count; ++i) {
    const auto item = static_cast<Item>(rng.UniformInt(4));
    const double length = item == Item::kDunnage ? rng.Uniform(2.0, 3.5) : rng.Uniform(0.6, 1.3);
    const double width = item == Item::kDunnage ? rng.Uniform(0.3, 0.6) : rng.Uniform(0.5, 1.0);
    const double radius = item == Item::kDrum ? 0.29 : item == Item::kCone ? 0.17 : 0.5 * std::hypot(length, width);
    const double yaw = rng.Uniform(0.0, std::numbers::pi);
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Vector2d c(rng.Uniform(where.min().x() + radius, where.max().x() - radius),
                       rng.Uniform(where.min().y() + radius, where.max().y() - radius));
      if (!layout.Free(c, radius)) continue;
      const Vector3d base(c.x(), c.y(), z);
      const std::string name = "clutter " + std::to_string(placed + 1);
      Status s;
      switch (item) {
        case Item::kCrate: s = AddBox(scene, name + " crate", Timber(), base, yaw, length, width, rng.Uniform(0.4, 1.0)); break;
        case Item::kDunnage: s = AddBox(scene, name + " dunnage", Timber(), base, yaw, length, width, rng.Uniform(0.15, 0.3)); break;
        case Item::kDrum: s = AddDrum(scene, name + " drum", base, radius, 0.88); break;
        case Item::kCone: s = AddCone(scene, name + " cone", base); break;
      }
      if (!s.ok()) return s.error();
      layout.Take(c, radius);
      ++placed;
      break;
    }
  }
  return placed;
}

}  // namespace asbuilt::synth
