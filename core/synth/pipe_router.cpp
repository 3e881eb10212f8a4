#include "core/synth/pipe_router.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/synth/cone_surface.h"
#include "core/synth/cylinder_surface.h"
#include "core/synth/torus_surface.h"

namespace asbuilt::synth {

PipeRouter::PipeRouter(Scene& scene, std::string line, catalog::PipeSize size, const Eigen::Vector3d& start,
                       const Eigen::Vector3d& direction, Material material, int32_t previous)
    : scene_(&scene),
      line_(std::move(line)),
      size_(std::move(size)),
      position_(start),
      direction_(direction.normalized()),
      material_(std::move(material)),
      previous_(previous) {}

double PipeRouter::BendRadius(const catalog::PipeSize& size) {
  return std::max(1.5 * size.nominal_size_m, size.outside_diameter_m);
}

double PipeRouter::TeeCentreToEnd(const catalog::PipeSize& size) {
  // B16.9 straight tees: C = 64 mm at NPS 2, 143 at NPS 6, 254 at NPS 12.
  return 0.02 + 0.72 * size.outside_diameter_m;
}

int32_t PipeRouter::NewObject(ObjectType type, const std::string& what) {
  const std::string name = line_ + " " + what + " " + std::to_string(++pieces_);
  return scene_->AddObject(type, name, material_, line_);
}

void PipeRouter::Link(int32_t id) {
  if (previous_ != kNoObject) scene_->Connect(previous_, id);
  previous_ = id;
}

namespace {
CylinderTruth CylinderOf(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, double radius, double length,
                         const catalog::PipeSize& size) {
  return {start, dir, radius, length, size.standard, size.nominal};
}
}  // namespace

Result<int32_t> PipeRouter::Straight(double length) {
  auto cylinder = CylinderSurface::Create(position_, direction_, radius(), length);
  if (!cylinder.ok()) return MakeError(cylinder.error().code, line_ + " pipe: " + cylinder.error().message);
  const int32_t id = NewObject(ObjectType::kPipe, "pipe");
  scene_->object(id).truth.cylinder = CylinderOf(position_, direction_, radius(), length, size_);
  scene_->AddSurface(id, std::make_shared<CylinderSurface>(std::move(cylinder).value()));
  position_ += length * direction_;
  Link(id);
  return id;
}

Result<int32_t> PipeRouter::Bend(const Eigen::Vector3d& toward, double angle_rad) {
  const Eigen::Vector3d side = toward - toward.dot(direction_) * direction_;
  if (side.norm() < 1e-9) {
    return MakeError(ErrorCode::kInvalidArgument, line_ + " elbow: turn direction is parallel to the run");
  }
  const Eigen::Vector3d turn = side.normalized();
  const double bend = BendRadius(size_);
  const Eigen::Vector3d centre = position_ + bend * turn;
  const Eigen::Vector3d start_direction = -turn;
  const Eigen::Vector3d normal = start_direction.cross(direction_);
  auto torus = TorusSurface::Create(centre, start_direction, normal, bend, radius(), angle_rad);
  if (!torus.ok()) return MakeError(torus.error().code, line_ + " elbow: " + torus.error().message);
  const int32_t id = NewObject(ObjectType::kElbow, "elbow");
  const Eigen::Vector3d end = torus->CentreLine(angle_rad);
  const Eigen::Vector3d end_direction = torus->Tangent(angle_rad);
  scene_->object(id).truth.elbow =
      ElbowTruth{centre, start_direction, normal, bend, radius(), angle_rad, position_, end, size_.standard,
                 size_.nominal};
  scene_->AddSurface(id, std::make_shared<TorusSurface>(std::move(torus).value()));
  position_ = end;
  direction_ = end_direction.normalized();
  Link(id);
  return id;
}

Result<int32_t> PipeRouter::Reduce(const catalog::PipeSize& to) {
  const double length = 0.05 + 0.5 * std::max(size_.outside_diameter_m, to.outside_diameter_m);
  const double r_end = 0.5 * to.outside_diameter_m;
  auto cone = ConeSurface::Create(position_, direction_, length, radius(), r_end);
  if (!cone.ok()) return MakeError(cone.error().code, line_ + " reducer: " + cone.error().message);
  const int32_t id = NewObject(ObjectType::kReducer, "reducer");
  scene_->object(id).truth.reducer =
      ReducerTruth{position_, direction_, length, radius(), r_end, size_.standard, size_.nominal, to.nominal};
  scene_->AddSurface(id, std::make_shared<ConeSurface>(std::move(cone).value()));
  position_ += length * direction_;
  size_ = to;
  Link(id);
  return id;
}

Result<int32_t> PipeRouter::FlangePair() {
  // Class 150 weld-neck proportions, fitted to B16.5 NPS 2..12: flange OD
  // 1.35 OD + 70 mm, thickness 18 mm + 0.045 OD, hub 35 mm + 0.15 OD long
  // from radius r + 9 mm + 0.03 OD down to the pipe radius.
  const double od = size_.outside_diameter_m;
  const double r = radius();
  const double outer = 0.5 * (1.35 * od + 0.07);
  const double thickness = 0.018 + 0.045 * od;
  const double hub_length = 0.035 + 0.15 * od;
  const double hub_radius = r + 0.009 + 0.03 * od;
  int32_t id = kNoObject;
  for (int k = 0; k < 2; ++k) {
    // The first flange: hub then disk; the second mirrors it: disk then hub.
    const Eigen::Vector3d disk_start = position_ + (k == 0 ? hub_length : 0.0) * direction_;
    const Eigen::Vector3d hub_start = k == 0 ? position_ : Eigen::Vector3d(disk_start + thickness * direction_);
    CylinderCaps caps;
    caps.start = caps.end = true;
    caps.start_inner_radius = k == 0 ? hub_radius : r;
    caps.end_inner_radius = k == 0 ? r : hub_radius;
    auto disk = CylinderSurface::Create(disk_start, direction_, outer, thickness, caps);
    auto hub = k == 0 ? ConeSurface::Create(hub_start, direction_, hub_length, r, hub_radius)
                      : ConeSurface::Create(hub_start, direction_, hub_length, hub_radius, r);
    if (!disk.ok()) return MakeError(disk.error().code, line_ + " flange: " + disk.error().message);
    if (!hub.ok()) return MakeError(hub.error().code, line_ + " flange hub: " + hub.error().message);
    id = NewObject(ObjectType::kFlange, "flange");
    scene_->object(id).truth.flange =
        FlangeTruth{disk_start, direction_, outer, thickness, r, hub_radius, hub_length, size_.standard,
                    size_.nominal};
    scene_->AddSurface(id, std::make_shared<CylinderSurface>(std::move(disk).value()));
    scene_->AddSurface(id, std::make_shared<ConeSurface>(std::move(hub).value()));
    position_ += (hub_length + thickness) * direction_;
    Link(id);
  }
  return id;
}

Result<PipeRouter> PipeRouter::Tee(const Eigen::Vector3d& branch) {
  const Eigen::Vector3d side = branch - branch.dot(direction_) * direction_;
  if (side.norm() < 1e-9) {
    return MakeError(ErrorCode::kInvalidArgument, line_ + " tee: branch direction is parallel to the run");
  }
  const Eigen::Vector3d branch_dir = side.normalized();
  const double c = TeeCentreToEnd(size_);
  auto run = CylinderSurface::Create(position_, direction_, radius(), 2.0 * c);
  const Eigen::Vector3d mid = position_ + c * direction_;
  auto stub = CylinderSurface::Create(mid, branch_dir, radius(), c);
  if (!run.ok() || !stub.ok()) {
    return MakeError(ErrorCode::kInvalidArgument, line_ + " tee: " + (run.ok() ? stub : run).error().message);
  }
  const int32_t id = NewObject(ObjectType::kTee, "tee");
  scene_->object(id).truth.tee = TeeTruth{CylinderOf(position_, direction_, radius(), 2.0 * c, size_),
                                          CylinderOf(mid, branch_dir, radius(), c, size_)};
  scene_->AddSurface(id, std::make_shared<CylinderSurface>(std::move(run).value()));
  scene_->AddSurface(id, std::make_shared<CylinderSurface>(std::move(stub).value()));
  position_ += 2.0 * c * direction_;
  Link(id);
  PipeRouter branch_router(*scene_, line_, size_, mid + c * branch_dir, branch_dir, material_, id);
  branch_router.pieces_ = pieces_ + 100;  // distinct names along the branch
  return branch_router;
}

}  // namespace asbuilt::synth
