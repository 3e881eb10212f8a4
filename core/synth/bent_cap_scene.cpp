#include "core/synth/bent_cap_scene.h"

#include <cmath>
#include <memory>
#include <numbers>

#include "core/synth/cylinder_surface.h"
#include "core/synth/ground_plane.h"
#include "core/synth/prism_object.h"
#include "core/synth/rng.h"
#include "core/synth/sections.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

constexpr int32_t kCapId = 1;

Status ValidateBentCap(const BentCapSceneOptions& o) {
  const bool ok = o.origin.allFinite() && o.length_m >= 2.0 && o.length_m <= 60.0 && o.base_width_m >= 0.5 &&
                  o.base_width_m <= 10.0 && o.height_m > 0.0 && o.height_m <= 10.0 && o.ledge_height_m > 0.0 &&
                  o.ledge_height_m < o.height_m && o.stem_bottom_m < o.base_width_m && o.stem_top_m > 0.0 &&
                  o.stem_top_m <= o.stem_bottom_m && std::isfinite(o.yaw_deg);
  if (ok) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument,
                   "bent cap scene: need length in [2, 60] m, base width in [0.5, 10] m, 0 < ledge height < height "
                   "<= 10 m, 0 < stem top <= stem bottom < base width, finite origin and yaw");
}

// Inverted T with a tapered stem, bottom centred on (0, 0), counter-clockwise.
Ring2d TaperedTeeSection(const BentCapSceneOptions& o) {
  const double b = o.base_width_m / 2, sb = o.stem_bottom_m / 2, st = o.stem_top_m / 2;
  return {{-b, 0.0}, {b, 0.0}, {b, o.ledge_height_m}, {sb, o.ledge_height_m},
          {st, o.height_m}, {-st, o.height_m}, {-sb, o.ledge_height_m}, {-b, o.ledge_height_m}};
}

// Two rows of stubs along the top, 0.6 m apart, random projection.
Status AddTopRebar(Scene& scene, const Vector3d& start, const Vector3d& along, const Vector3d& across,
                   const BentCapSceneOptions& o, Rng& rng) {
  const Material steel = StandardMaterial("rebar_steel");
  const double embed = 0.1, radius = 0.0125;
  int count = 0;
  for (double t = 0.8; t < o.length_m - 0.7; t += 0.6) {
    for (double side : {-0.3, 0.3}) {
      const Vector3d base = start + t * along + side * across + Vector3d(0, 0, o.height_m - embed);
      const double stub = embed + rng.Uniform(0.15, 0.3);
      CylinderCaps caps;
      caps.end = true;
      auto bar = CylinderSurface::Create(base, Vector3d::UnitZ(), radius, stub, caps);
      if (!bar.ok()) return bar.error();
      const int32_t id = scene.AddObject(ObjectType::kRebar, "cap rebar " + std::to_string(++count), steel);
      scene.object(id).truth.cylinder = CylinderTruth{base, Vector3d::UnitZ(), radius, stub, "", ""};
      scene.AddSurface(id, std::make_shared<CylinderSurface>(std::move(bar).value()));
      scene.Connect(kCapId, id);
    }
  }
  return Status::Ok();
}

}  // namespace

Result<Scene> BuildBentCapScene(const BentCapSceneOptions& o, uint64_t seed) {
  if (Status s = ValidateBentCap(o); !s.ok()) return s.error();
  Rng rng(DeriveSeed(seed, 0x62656e74ULL));
  Scene scene("bent-cap", seed, o.origin);
  const double yaw = o.yaw_deg * std::numbers::pi / 180.0;
  const Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
  const Vector3d across = Vector3d::UnitZ().cross(along);
  const double margin = 8.0;
  const Eigen::AlignedBox2d ground(Eigen::Vector2d(-margin, -margin),
                                   Eigen::Vector2d(o.length_m + margin, 2.0 * margin));
  if (auto id = AddGroundPlane(scene, ObjectType::kGround, "ground", StandardMaterial("soil"), ground); !id.ok()) {
    return id.error();
  }
  const Vector3d start(0.0, 3.0, 0.0);
  PrismPlacement cap{TaperedTeeSection(o), start, along, across, o.length_m};
  auto cap_id = AddPrismObject(scene, ObjectType::kBentCap, "bent cap", StandardMaterial("concrete"), cap);
  if (!cap_id.ok()) return cap_id.error();
  if (o.rebar) {
    if (Status s = AddTopRebar(scene, start, along, across, o, rng); !s.ok()) return s.error();
  }
  if (o.girder) {
    const double girder_length = std::min(12.0, o.length_m);
    PrismPlacement girder{TrapezoidSection(0.6, 0.4, 0.9), start + 3.0 * along + (0.5 * o.base_width_m + 3.0) * across,
                          along, across, girder_length};
    if (auto id = AddPrismObject(scene, ObjectType::kPrecastBeam, "girder", StandardMaterial("concrete"), girder);
        !id.ok()) {
      return id.error();
    }
  }
  auto& stations = scene.default_stations();
  const Vector3d mid = start + 0.5 * o.length_m * along;
  for (double s : {-1.0, 1.0}) {
    stations.push_back(mid + s * 6.0 * across + Vector3d(0, 0, 1.6));
    stations.push_back(start + (0.5 * o.length_m + s * (0.5 * o.length_m + 4.0)) * along + Vector3d(0, 0, 1.6));
  }
  scene.Finalize();
  return scene;
}

}  // namespace asbuilt::synth
