#include "core/synth/precast_yard_scene.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/synth/cylinder_surface.h"
#include "core/synth/ground_plane.h"
#include "core/synth/prism_object.h"
#include "core/synth/sections.h"
#include "core/synth/yard_clutter.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

constexpr double kCellX = 13.0;  // grid cell: room for a 10 m component at 12 deg yaw
constexpr double kCellY = 5.0;
constexpr double kEmbed = 0.1;   // rebar embedded this deep into the concrete

Status Check(bool ok, const std::string& what) {
  if (ok) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument, "precast yard: " + what);
}

Status Validate(const PrecastYardOptions& o) {
  for (const Status& s : {
           Check(o.origin.allFinite(), "origin must be finite"),
           Check(o.beams >= 0 && o.beams <= 40, "beams must be in [0, 40]"),
           Check(o.bent_caps >= 0 && o.bent_caps <= 40, "bent_caps must be in [0, 40]"),
           Check(o.beams + o.bent_caps >= 1, "beams + bent_caps must be at least 1"),
           Check(o.rebar_spacing_m >= 0.1 && o.rebar_spacing_m <= 5.0, "rebar_spacing_m must be in [0.1, 5]"),
           Check(o.max_yaw_deg >= 0.0 && o.max_yaw_deg <= 90.0, "max_yaw_deg must be in [0, 90]"),
       }) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

class YardBuilder {
 public:
  YardBuilder(const PrecastYardOptions& o, uint64_t seed)
      : o_(o), rng_(DeriveSeed(seed, 0x79617264ULL)), scene_("precast-yard", seed, o.origin) {}
  Result<Scene> Build();

 private:
  // A horizontal placement in cell `slot`: the component's long axis, its
  // across direction, and the start of its axis on the ground.
  struct Pose {
    Vector3d along, across, start;
  };
  Pose PoseFor(int slot, double length);
  Status AddBeam(int slot, int index);
  Status AddInvertedTee(int slot, int index);
  Status AddHammerhead(int slot, int index);
  Status AddRebarRow(int32_t host, const Vector3d& from, const Vector3d& to, double top_z,
                     const Vector3d& across, double offset);

  const PrecastYardOptions& o_;
  Rng rng_;
  Scene scene_;
  int rebar_count_ = 0;
};

YardBuilder::Pose YardBuilder::PoseFor(int slot, double length) {
  const Vector3d cell_centre((slot % 2 + 0.5) * kCellX, (slot / 2 + 0.5) * kCellY, 0.0);
  const double yaw = rng_.Uniform(-1.0, 1.0) * o_.max_yaw_deg * std::numbers::pi / 180.0;
  Pose pose;
  pose.along = Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  pose.across = Vector3d::UnitZ().cross(pose.along);
  const Vector3d jitter(rng_.Uniform(-0.5, 0.5), rng_.Uniform(-0.3, 0.3), 0.0);
  pose.start = cell_centre + jitter - 0.5 * length * pose.along;
  return pose;
}

Status YardBuilder::AddRebarRow(int32_t host, const Vector3d& from, const Vector3d& to, double top_z,
                                const Vector3d& across, double offset) {
  if (!o_.rebar) return Status::Ok();
  const Material steel = StandardMaterial("rebar_steel");
  const double length = (to - from).norm();
  const int count = std::max(1, static_cast<int>(std::floor(length / o_.rebar_spacing_m)));
  static const double kBarDiameters[] = {0.016, 0.020, 0.025, 0.032};
  const double radius = 0.5 * kBarDiameters[rng_.UniformInt(4)];
  for (int i = 0; i < count; ++i) {
    const Vector3d at = from + (to - from) * ((i + 0.5) / count) + offset * across;
    const double projection = rng_.Uniform(0.15, 0.35);
    const Vector3d base(at.x(), at.y(), top_z - kEmbed);
    CylinderCaps caps;
    caps.end = true;  // the cut end; the other one is inside the concrete
    auto bar = CylinderSurface::Create(base, Vector3d::UnitZ(), radius, kEmbed + projection, caps);
    if (!bar.ok()) return bar.error();
    const int32_t id = scene_.AddObject(ObjectType::kRebar, "rebar " + std::to_string(++rebar_count_), steel);
    scene_.object(id).truth.cylinder = CylinderTruth{base, Vector3d::UnitZ(), radius, kEmbed + projection, "", ""};
    scene_.AddSurface(id, std::make_shared<CylinderSurface>(std::move(bar).value()));
    scene_.Connect(host, id);
  }
  return Status::Ok();
}

Status YardBuilder::AddBeam(int slot, int index) {
  const double length = rng_.Uniform(6.0, 10.0);
  const double bottom = rng_.Uniform(0.5, 0.7), top = rng_.Uniform(0.3, 0.45), height = rng_.Uniform(0.6, 1.0);
  const Pose pose = PoseFor(slot, length);
  PrismPlacement placement{TrapezoidSection(bottom, top, height), pose.start, pose.along, pose.across, length};
  auto id = AddPrismObject(scene_, ObjectType::kPrecastBeam, "girder " + std::to_string(index),
                           StandardMaterial("concrete"), placement);
  if (!id.ok()) return id.error();
  const Vector3d from = pose.start + 0.3 * pose.along, to = pose.start + (length - 0.3) * pose.along;
  for (double offset : {-0.25 * top, 0.25 * top}) {
    if (Status s = AddRebarRow(*id, from, to, height, pose.across, offset); !s.ok()) return s;
  }
  return Status::Ok();
}

Status YardBuilder::AddInvertedTee(int slot, int index) {
  const double length = rng_.Uniform(7.0, 10.0);
  const double base_width = rng_.Uniform(1.6, 2.0), ledge = rng_.Uniform(0.4, 0.5);
  const double stem = rng_.Uniform(0.9, 1.1), height = rng_.Uniform(1.2, 1.5);
  const Pose pose = PoseFor(slot, length);
  PrismPlacement placement{InvertedTeeSection(base_width, ledge, stem, height), pose.start, pose.along, pose.across,
                           length};
  auto id = AddPrismObject(scene_, ObjectType::kBentCap, "inverted-T cap " + std::to_string(index),
                           StandardMaterial("concrete"), placement);
  if (!id.ok()) return id.error();
  const Vector3d from = pose.start + 0.4 * pose.along, to = pose.start + (length - 0.4) * pose.along;
  for (double offset : {-0.3 * stem, 0.0, 0.3 * stem}) {
    if (Status s = AddRebarRow(*id, from, to, height, pose.across, offset); !s.ok()) return s;
  }
  return Status::Ok();
}

Status YardBuilder::AddHammerhead(int slot, int index) {
  // The elevation (top length x height) is the section, extruded across its
  // width: section u along the cap, v up, so the axis is along x u = -across.
  const double top = rng_.Uniform(7.0, 10.0), bottom = rng_.Uniform(2.5, 3.5);
  const double height = rng_.Uniform(1.4, 1.8), end_height = rng_.Uniform(0.7, 0.9);
  const double seat_width = rng_.Uniform(0.35, 0.5), seat_depth = rng_.Uniform(0.25, 0.35);
  const double width = rng_.Uniform(1.5, 2.0);
  const Pose pose = PoseFor(slot, top);
  const Vector3d centre = pose.start + 0.5 * top * pose.along;
  PrismPlacement placement{HammerheadSection(top, bottom, height, end_height, seat_width, seat_depth),
                           centre + 0.5 * width * pose.across, -pose.across, pose.along, width};
  auto id = AddPrismObject(scene_, ObjectType::kBentCap, "hammerhead cap " + std::to_string(index),
                           StandardMaterial("concrete"), placement);
  if (!id.ok()) return id.error();
  const double inner = 0.5 * top - seat_width - 0.3;
  const Vector3d from = centre - inner * pose.along, to = centre + inner * pose.along;
  for (double offset : {-0.25 * width, 0.25 * width}) {
    if (Status s = AddRebarRow(*id, from, to, height, pose.across, offset); !s.ok()) return s;
  }
  return Status::Ok();
}

Result<Scene> YardBuilder::Build() {
  const int components = o_.beams + o_.bent_caps;
  const int rows = (components + 1) / 2;
  const Eigen::AlignedBox2d ground(Eigen::Vector2d(-6.0, -6.0), Eigen::Vector2d(2 * kCellX + 6.0, rows * kCellY + 6.0));
  if (auto id = AddGroundPlane(scene_, ObjectType::kGround, "ground", StandardMaterial("soil"), ground); !id.ok()) {
    return id.error();
  }
  int slot = 0;
  for (int i = 0; i < o_.beams; ++i) {
    if (Status s = AddBeam(slot++, i + 1); !s.ok()) return s.error();
  }
  for (int i = 0; i < o_.bent_caps; ++i) {
    const Status s = i % 2 == 0 ? AddInvertedTee(slot++, i + 1) : AddHammerhead(slot++, i + 1);
    if (!s.ok()) return s.error();
  }
  // Stations on the aisles around and between the rows, tripod height.
  const double y_max = rows * kCellY;
  auto& stations = scene_.default_stations();
  stations = {Vector3d(kCellX, -3.0, 1.6), Vector3d(kCellX, y_max + 3.0, 1.6), Vector3d(-3.0, 0.5 * y_max, 1.6),
              Vector3d(2 * kCellX + 3.0, 0.5 * y_max, 1.6)};
  if (auto placed = AddYardClutter(scene_, ground, o_.clutter, 0.8, rng_); !placed.ok()) return placed.error();
  scene_.Finalize();
  return std::move(scene_);
}

}  // namespace

Result<Scene> BuildPrecastYard(const PrecastYardOptions& options, uint64_t seed) {
  if (Status s = Validate(options); !s.ok()) return s.error();
  YardBuilder builder(options, seed);
  return builder.Build();
}

}  // namespace asbuilt::synth
