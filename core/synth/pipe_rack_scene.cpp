#include "core/synth/pipe_rack_scene.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/synth/ground_plane.h"
#include "core/synth/pipe_router.h"
#include "core/synth/prism_object.h"
#include "core/synth/sections.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;
constexpr double kHalfPi = std::numbers::pi / 2;

// HEB 200 columns, IPE 240 beams, HEB 160 offcuts (depth, width, web, flange).
constexpr double kColumn[4] = {0.200, 0.200, 0.009, 0.015};
constexpr double kBeam[4] = {0.240, 0.120, 0.0062, 0.0098};
constexpr double kOffcut[4] = {0.160, 0.160, 0.008, 0.013};
constexpr double kLevelSpacing = 1.5;

Status Check(bool ok, const std::string& what) {
  if (ok) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument, "pipe rack: " + what);
}

Status Validate(const PipeRackOptions& o) {
  for (const Status& s : {
           Check(o.origin.allFinite(), "origin must be finite"),
           Check(o.length_m >= 3.0 && o.length_m <= 200.0, "length_m must be in [3, 200]"),
           Check(o.bay_m >= 2.0 && o.bay_m <= 20.0, "bay_m must be in [2, 20]"),
           Check(o.pipes >= 1 && o.pipes <= 16, "pipes must be in [1, 16]"),
           Check(o.levels == 1 || o.levels == 2, "levels must be 1 or 2"),
           Check(o.walls >= 0 && o.walls <= 2, "walls must be 0, 1 or 2"),
           Check(o.height_m >= 1.0 && o.height_m <= 30.0, "height_m must be in [1, 30]"),
           Check(o.min_gap_m >= 0.005 && o.min_gap_m <= o.max_gap_m && o.max_gap_m <= 2.0,
                 "gaps must satisfy 0.005 <= min_gap_m <= max_gap_m <= 2"),
           Check(o.wall_gap_m >= 0.005 && o.wall_gap_m <= 2.0, "wall_gap_m must be in [0.005, 2]"),
           Check(o.clutter >= 0 && o.clutter <= 50, "clutter must be in [0, 50]"),
       }) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

// A box section centred on (0, 0).
Ring2d CentredRectangle(double a, double b) {
  return {{-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}};
}

class RackBuilder {
 public:
  RackBuilder(const PipeRackOptions& o, uint64_t seed, std::vector<catalog::PipeSize> sizes)
      : o_(o), rng_(DeriveSeed(seed, 0x7261636bULL)), sizes_(std::move(sizes)), scene_("pipe-rack", seed, o.origin) {}

  Result<Scene> Build();

 private:
  struct PlannedPipe {
    catalog::PipeSize size;
    double y = 0.0;
  };

  const catalog::PipeSize& Pick(double lo_m, double hi_m);
  const catalog::PipeSize& NextSmaller(const catalog::PipeSize& s) const;
  std::vector<PlannedPipe> PlanLevel(int count, int level);
  double ClearX(double lo, double hi, double length);
  Status AddWalls();
  Status AddFrames();
  Status AddLine(int index, const PlannedPipe& p, double z_axis);
  Status AddShoes();
  Status AddClutter();
  Material PipeMaterial();

  const PipeRackOptions& o_;
  Rng rng_;
  std::vector<catalog::PipeSize> sizes_;
  Scene scene_;
  double wall_y_ = 2.0;  // face of the back wall
  double back_y_ = 0.0, front_y_ = 0.0;  // column lines (back columns only without a wall)
  double pipe_limit_y_ = 0.0;  // the pipes start this far back (wall face or back columns)
  bool back_columns_ = false;
  std::vector<double> frame_x_;
  std::vector<double> beam_top_;         // per level
  std::vector<std::vector<PlannedPipe>> levels_;
  std::vector<int32_t> straight_pipes_;  // candidates for shoes
  std::vector<int> straight_level_;
};

const catalog::PipeSize& RackBuilder::Pick(double lo_m, double hi_m) {
  std::vector<const catalog::PipeSize*> fit;
  for (const auto& s : sizes_) {
    if (s.nominal_size_m >= lo_m - 1e-9 && s.nominal_size_m <= hi_m + 1e-9) fit.push_back(&s);
  }
  if (fit.empty()) return sizes_[sizes_.size() / 2];
  return *fit[rng_.UniformInt(fit.size())];
}

const catalog::PipeSize& RackBuilder::NextSmaller(const catalog::PipeSize& s) const {
  for (size_t i = sizes_.size(); i-- > 1;) {
    if (sizes_[i].nominal == s.nominal) return sizes_[i - 1];
  }
  return sizes_.front();
}

Material RackBuilder::PipeMaterial() {
  static const char* kNames[] = {"painted_steel", "galvanised_steel", "insulation_jacket"};
  return StandardMaterial(kNames[rng_.UniformInt(3)]);
}

std::vector<RackBuilder::PlannedPipe> RackBuilder::PlanLevel(int count, int level) {
  // Nominal size ranges per line role (metres of nominal size: NPS x 25.4 mm).
  static const double kRanges[5][2] = {{0.10, 0.16}, {0.20, 0.26}, {0.075, 0.155}, {0.075, 0.105}, {0.05, 0.08}};
  std::vector<PlannedPipe> planned;
  double y = pipe_limit_y_ - o_.wall_gap_m;  // the wall-side surface of the next pipe
  for (int i = 0; i < count; ++i) {
    const catalog::PipeSize& size = level == 0 ? (i < 5 ? Pick(kRanges[i][0], kRanges[i][1]) : Pick(0.05, 0.21))
                                               : Pick(0.025, 0.105);
    const double r = 0.5 * size.outside_diameter_m;
    planned.push_back({size, y - r});
    y -= 2 * r + rng_.Uniform(o_.min_gap_m, o_.max_gap_m);
  }
  return planned;
}

double RackBuilder::ClearX(double lo, double hi, double length) {
  // A start x for a fitting of `length` that keeps 0.3 m clear of every frame.
  for (int attempt = 0; attempt < 64; ++attempt) {
    const double x = rng_.Uniform(lo, std::max(lo, hi - length));
    const bool clear = std::none_of(frame_x_.begin(), frame_x_.end(), [&](double fx) {
      return fx > x - 0.3 - kColumn[1] && fx < x + length + 0.3 + kColumn[1];
    });
    if (clear) return x;
  }
  return lo;
}

Status RackBuilder::AddWalls() {
  const double height = beam_top_.back() + 2.0;
  const double floor_y0 = front_y_ - 7.0;
  if (o_.walls >= 1) {
    PrismPlacement wall{RectangleSection(0.25, height), Vector3d(-3.0, wall_y_ + 0.125, 0.0), Vector3d::UnitX(),
                        Vector3d::UnitY(), o_.length_m + 6.0};
    if (auto id = AddPrismObject(scene_, ObjectType::kWall, "back wall", StandardMaterial("plaster"), wall); !id.ok()) {
      return id.error();
    }
  }
  if (o_.walls >= 2) {
    PrismPlacement wall{RectangleSection(0.25, height), Vector3d(-3.125, floor_y0, 0.0), Vector3d::UnitY(),
                        -Vector3d::UnitX(), wall_y_ - floor_y0};
    if (auto id = AddPrismObject(scene_, ObjectType::kWall, "side wall", StandardMaterial("concrete"), wall); !id.ok()) {
      return id.error();
    }
  }
  const Eigen::AlignedBox2d floor(Eigen::Vector2d(-3.0, floor_y0), Eigen::Vector2d(o_.length_m + 3.0, wall_y_));
  auto floor_id = AddGroundPlane(scene_, ObjectType::kFloor, "floor", StandardMaterial("concrete"), floor);
  return floor_id.ok() ? Status::Ok() : Status(floor_id.error());
}

Status RackBuilder::AddFrames() {
  const Material steel = StandardMaterial("yellow_paint");
  const double column_top = beam_top_.back();
  // With a back wall the beams are anchored 0.1 m into it (a wall-supported
  // rack, so the first pipe can run a few cm from the wall); without one a
  // second column line carries them.
  std::vector<double> column_lines = {front_y_};
  if (back_columns_) column_lines.push_back(back_y_);
  const double beam_back_y = back_columns_ ? back_y_ + 0.5 * kColumn[0] : wall_y_ + 0.1;
  int k = 0;
  for (double x : frame_x_) {
    ++k;
    for (double y : column_lines) {
      PrismPlacement column{ISection(kColumn[0], kColumn[1], kColumn[2], kColumn[3]), Vector3d(x, y, 0.0),
                            Vector3d::UnitZ(), Vector3d::UnitX(), column_top};
      auto id = AddPrismObject(scene_, ObjectType::kColumn, "column " + std::to_string(k) + (y == back_y_ ? "B" : "A"),
                               steel, column);
      if (!id.ok()) return id.error();
    }
    for (size_t level = 0; level < beam_top_.size(); ++level) {
      const double y0 = beam_back_y;
      PrismPlacement beam{ISection(kBeam[0], kBeam[1], kBeam[2], kBeam[3]),
                          Vector3d(x, y0, beam_top_[level] - 0.5 * kBeam[0]), -Vector3d::UnitY(), Vector3d::UnitX(),
                          y0 - (front_y_ - 0.5 * kColumn[0])};
      auto id = AddPrismObject(scene_, ObjectType::kBeam,
                               "beam " + std::to_string(k) + " level " + std::to_string(level + 1), steel, beam);
      if (!id.ok()) return id.error();
    }
  }
  // Longitudinal bracing between the frames, below the first level.
  for (double y : column_lines) {
    PrismPlacement stringer{ISection(kBeam[0], kBeam[1], kBeam[2], kBeam[3]),
                            Vector3d(frame_x_.front(), y, beam_top_[0] - 0.8), Vector3d::UnitX(), Vector3d::UnitY(),
                            frame_x_.back() - frame_x_.front()};
    auto id = AddPrismObject(scene_, ObjectType::kBeam, y == back_y_ ? "stringer B" : "stringer A", steel, stringer);
    if (!id.ok()) return id.error();
  }
  return Status::Ok();
}

Status RackBuilder::AddLine(int index, const PlannedPipe& p, double z_axis) {
  const std::string line = "L-" + std::string(index < 9 ? "0" : "") + std::to_string(index + 1);
  const double x_start = -1.0, x_end = o_.length_m + 1.0;
  PipeRouter run(scene_, line, p.size, Vector3d(x_start, p.y, z_axis), Vector3d::UnitX(), PipeMaterial());
  auto straight = [&](PipeRouter& r, double length) -> Status {
    auto id = r.Straight(length);
    if (!id.ok()) return id.error();
    if (std::abs(r.direction().x()) > 0.999) {
      straight_pipes_.push_back(*id);
      straight_level_.push_back(z_axis > beam_top_[0] + kLevelSpacing * 0.5 ? 1 : 0);
    }
    return Status::Ok();
  };
  const int role = z_axis > beam_top_[0] + kLevelSpacing * 0.5 ? 4 + (index % 2) * 4 : index;
  Status s;
  if (role == 0 || role == 8) {  // a flange joint
    const double x = ClearX(0.25 * o_.length_m, 0.75 * o_.length_m, 0.5);
    if (!(s = straight(run, x - x_start)).ok()) return s;
    if (auto id = run.FlangePair(); !id.ok()) return id.error();
    return straight(run, x_end - run.position().x());
  }
  if (role == 1) {  // a concentric reducer
    const double x = ClearX(0.3 * o_.length_m, 0.7 * o_.length_m, 0.3);
    if (!(s = straight(run, x - x_start)).ok()) return s;
    if (auto id = run.Reduce(NextSmaller(p.size)); !id.ok()) return id.error();
    return straight(run, x_end - run.position().x());
  }
  if (role == 2) {  // a drop past the rack end to a floor support
    if (!(s = straight(run, o_.length_m + 0.6 - x_start)).ok()) return s;
    if (auto id = run.Bend(-Vector3d::UnitZ(), kHalfPi); !id.ok()) return id.error();
    const double bend = PipeRouter::BendRadius(p.size);
    const double drop_to = std::min(0.9, run.position().z() - bend - 0.2);
    if (auto id = run.Straight(run.position().z() - drop_to - bend); !id.ok()) return id.error();
    if (auto id = run.Bend(-Vector3d::UnitY(), kHalfPi); !id.ok()) return id.error();
    const Vector3d foot = run.position() + 0.5 * Vector3d(0, -1, 0);
    if (auto id = run.Straight(1.0); !id.ok()) return id.error();
    const double top = foot.z() - run.radius();
    PrismPlacement post{CentredRectangle(0.1, 0.1), Vector3d(foot.x(), foot.y(), 0.0), Vector3d::UnitZ(),
                        Vector3d::UnitX(), top};
    auto id = AddPrismObject(scene_, ObjectType::kSupport, line + " floor support", StandardMaterial("painted_steel"),
                             post);
    return id.ok() ? Status::Ok() : Status(id.error());
  }
  if (role == 3) {  // a tee with a riser that turns over the outer pipes
    const double c = PipeRouter::TeeCentreToEnd(p.size);
    const double x = ClearX(0.3 * o_.length_m, 0.6 * o_.length_m, 2 * c);
    if (!(s = straight(run, x - x_start)).ok()) return s;
    auto branch = run.Tee(Vector3d::UnitZ());
    if (!branch.ok()) return branch.error();
    if (auto id = branch->Straight(0.4); !id.ok()) return id.error();
    if (auto id = branch->Bend(-Vector3d::UnitY(), kHalfPi); !id.ok()) return id.error();
    if (auto id = branch->Straight(1.2); !id.ok()) return id.error();
    return straight(run, x_end - run.position().x());
  }
  return straight(run, x_end - x_start);
}

Status RackBuilder::AddShoes() {
  // A pipe shoe on each beam a straight pipe crosses without touching it
  // (after a reducer the smaller pipe rides higher).
  for (size_t i = 0; i < straight_pipes_.size(); ++i) {
    const CylinderTruth c = *scene_.object(straight_pipes_[i]).truth.cylinder;
    const double top = beam_top_[static_cast<size_t>(straight_level_[i])];
    const double bottom = c.axis_point.z() - c.radius;
    if (bottom - top < 1e-4) continue;
    const double x0 = std::min(c.axis_point.x(), c.axis_point.x() + c.length);
    const double x1 = std::max(c.axis_point.x(), c.axis_point.x() + c.length);
    for (double fx : frame_x_) {
      if (fx < x0 + 0.1 || fx > x1 - 0.1) continue;
      PrismPlacement shoe{CentredRectangle(0.15, std::min(0.1, 1.2 * c.radius)),
                          Vector3d(fx, c.axis_point.y(), top), Vector3d::UnitZ(), Vector3d::UnitX(), bottom - top};
      auto id = AddPrismObject(scene_, ObjectType::kSupport, scene_.object(straight_pipes_[i]).truth.line + " shoe",
                               StandardMaterial("painted_steel"), shoe);
      if (!id.ok()) return id.error();
      scene_.Connect(*id, straight_pipes_[i]);
    }
  }
  return Status::Ok();
}

Status RackBuilder::AddClutter() {
  for (int c = 0; c < o_.clutter; ++c) {
    const double x = o_.length_m * (c + 0.5) / o_.clutter + rng_.Uniform(-0.3, 0.3);
    const double y = front_y_ - 1.5 + rng_.Uniform(-0.2, 0.2);
    const double yaw = rng_.Uniform(-0.5, 0.5);
    const Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
    const Vector3d across = Vector3d::UnitZ().cross(along);
    Result<int32_t> id = 0;
    switch (c % 3) {
      case 0: {  // an electrical cabinet
        PrismPlacement box{CentredRectangle(0.6, 0.4), Vector3d(x, y, 0.0), Vector3d::UnitZ(), along, 1.8};
        id = AddPrismObject(scene_, ObjectType::kClutter, "cabinet " + std::to_string(c), StandardMaterial("pvc"), box);
        break;
      }
      case 1: {  // a steel offcut lying on its flange
        const double length = rng_.Uniform(1.5, 2.5);
        PrismPlacement offcut{ISection(kOffcut[0], kOffcut[1], kOffcut[2], kOffcut[3]),
                              Vector3d(x, y, 0.5 * kOffcut[0]) - 0.5 * length * along, along, across, length};
        id = AddPrismObject(scene_, ObjectType::kBeam, "offcut " + std::to_string(c),
                            StandardMaterial("painted_steel"), offcut);
        break;
      }
      default: {  // a pallet-sized crate
        PrismPlacement crate{CentredRectangle(1.2, 0.8), Vector3d(x, y, 0.0), Vector3d::UnitZ(), along,
                             rng_.Uniform(0.15, 0.6)};
        id = AddPrismObject(scene_, ObjectType::kClutter, "crate " + std::to_string(c), StandardMaterial("pvc"), crate);
      }
    }
    if (!id.ok()) return id.error();
  }
  return Status::Ok();
}

Result<Scene> RackBuilder::Build() {
  beam_top_ = {o_.height_m};
  if (o_.levels == 2) beam_top_.push_back(o_.height_m + kLevelSpacing);
  const int bays = std::max(1, static_cast<int>(std::ceil(o_.length_m / o_.bay_m - 1e-9)));
  for (int k = 0; k <= bays; ++k) frame_x_.push_back(o_.length_m * k / bays);
  back_columns_ = o_.walls == 0;
  back_y_ = wall_y_ - 0.5 * kColumn[0];
  pipe_limit_y_ = back_columns_ ? wall_y_ - kColumn[0] : wall_y_;
  for (int level = 0; level < o_.levels; ++level) levels_.push_back(PlanLevel(level == 0 ? o_.pipes : 3, level));
  double innermost = pipe_limit_y_ - 1.2;
  for (const auto& level : levels_) {
    const auto& last = level.back();
    innermost = std::min(innermost, last.y - 0.5 * last.size.outside_diameter_m - 0.3);
  }
  front_y_ = innermost;

  if (Status s = AddWalls(); !s.ok()) return s.error();
  if (Status s = AddFrames(); !s.ok()) return s.error();
  int index = 0;
  for (size_t level = 0; level < levels_.size(); ++level) {
    for (const auto& p : levels_[level]) {
      const double z_axis = beam_top_[level] + 0.5 * p.size.outside_diameter_m;
      if (Status s = AddLine(index++, p, z_axis); !s.ok()) return s.error();
    }
  }
  if (Status s = AddShoes(); !s.ok()) return s.error();
  if (Status s = AddClutter(); !s.ok()) return s.error();

  scene_.default_stations() = {Vector3d(0.3 * o_.length_m, front_y_ - 4.0, 1.6),
                               Vector3d(0.75 * o_.length_m, front_y_ - 3.5, 1.6)};
  scene_.Finalize();
  return std::move(scene_);
}

}  // namespace

Result<Scene> BuildPipeRack(const PipeRackOptions& options, uint64_t seed) {
  if (Status s = Validate(options); !s.ok()) return s.error();
  const catalog::PipeCatalog& catalog = options.catalog ? *options.catalog : catalog::DefaultPipeCatalog();
  std::vector<catalog::PipeSize> sizes = catalog.OfStandard(options.standard);
  if (sizes.size() < 2) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "pipe rack: standard '" + options.standard + "' has fewer than 2 sizes in the catalog");
  }
  RackBuilder builder(options, seed, std::move(sizes));
  return builder.Build();
}

}  // namespace asbuilt::synth
