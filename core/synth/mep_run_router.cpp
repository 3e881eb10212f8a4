#include "core/synth/mep_run_router.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/bim/mep_component_geometry.h"

namespace asbuilt::synth {

namespace {

using Eigen::AlignedBox3d;
using Eigen::Vector3d;

constexpr double kDuctElbowLeg = 0.1;  // mitred duct elbow: port this far beyond the corner box
constexpr double kDuctTeeCollar = 0.1; // duct tee: run and branch this far beyond the other's section

AlignedBox3d Inflated(const AlignedBox3d& b, double by) {
  return AlignedBox3d(b.min() - Vector3d::Constant(by), b.max() + Vector3d::Constant(by));
}

// Half the section measured along `dir` (perpendicular to the run).
double HalfAcross(const MepSize& s, const Vector3d& run, const Vector3d& dir) {
  if (!s.duct()) return s.section.radius;
  const bim::SectionFrame f = bim::RectangularSectionFrame(run);
  return std::abs(dir.dot(f.width)) > std::abs(dir.dot(f.height)) ? 0.5 * s.section.width : 0.5 * s.section.height;
}

}  // namespace

MepLayoutMark Mark(const MepLayout& layout, int run) {
  const MepRun& r = layout.runs[static_cast<size_t>(run)];
  return {layout.design.components.size(), layout.design.connections.size(), r.components.size(), r.main_line.size()};
}

void Rollback(MepLayout& layout, int run, const MepLayoutMark& mark) {
  layout.design.components.resize(mark.components);
  layout.design.connections.resize(mark.connections);
  layout.nominal.resize(mark.components);
  layout.nominal_diameter_m.resize(mark.components);
  layout.component_run.resize(mark.components);
  layout.component_box.resize(mark.components);
  MepRun& r = layout.runs[static_cast<size_t>(run)];
  r.components.resize(mark.run_components);
  r.main_line.resize(mark.run_main);
}

MepRunRouter::MepRunRouter(MepLayout& layout, int run, MepSize size, const Vector3d& start, const Vector3d& direction,
                           bool main_line, int previous)
    : layout_(&layout),
      run_(run),
      size_(std::move(size)),
      position_(start),
      direction_(direction.normalized()),
      main_line_(main_line),
      previous_(previous),
      min_z_(layout.zone_bottom) {}

bool MepRunRouter::Clear(const AlignedBox3d& box) const {
  const MepLayout& l = *layout_;
  if (box.min().z() < min_z_ - 1e-9 || box.max().z() > l.zone_top + 1e-9) return false;
  const AlignedBox3d near_structure = Inflated(box, l.structure_clearance);
  for (const AlignedBox3d& o : l.obstacles) {
    if (o.intersects(near_structure)) return false;
  }
  const AlignedBox3d near_runs = Inflated(box, l.run_clearance);
  for (size_t i = 0; i < l.component_box.size(); ++i) {
    if (l.component_run[i] != run_ && l.component_box[i].intersects(near_runs)) return false;
  }
  return true;
}

int MepRunRouter::Commit(bim::DesignComponent c) {
  auto solids = bim::SolidsOf(c);
  if (!solids) return -1;
  const AlignedBox3d box = bim::BoundsOf(*solids);
  if (!Clear(box)) return -1;
  MepLayout& l = *layout_;
  const int index = static_cast<int>(l.design.components.size());
  MepRun& run = l.runs[static_cast<size_t>(run_)];
  c.name = run.name + " " + std::to_string(run.components.size() + 1);
  l.design.components.push_back(std::move(c));
  l.nominal.push_back(size_.nominal);
  l.nominal_diameter_m.push_back(size_.nominal_diameter_m);
  l.component_run.push_back(run_);
  l.component_box.push_back(box);
  run.components.push_back(index);
  if (main_line_) run.main_line.push_back(index);
  if (previous_ >= 0) l.design.connections.push_back({previous_, index, bim::ConnectionSource::kPorts, 0});
  previous_ = index;
  return index;
}

int MepRunRouter::Straight(double length) {
  bim::DesignComponent c;
  c.kind = size_.duct() ? bim::DesignKind::kDuctSegment : bim::DesignKind::kPipeSegment;
  c.section = size_.section;
  c.start = position_;
  c.end = position_ + length * direction_;
  c.ports = {MakePort(c.start, -direction_), MakePort(c.end, direction_)};
  const int index = Commit(std::move(c));
  if (index >= 0) position_ += length * direction_;
  return index;
}

bool MepRunRouter::Straights(double length, Rng& rng) {
  const MepLayoutMark mark = Mark(*layout_, run_);
  const MepRunRouter saved = *this;
  double left = length;
  while (left > 1e-9) {
    double piece = size_.duct() ? rng.Uniform(2.0, 4.0) : rng.Uniform(3.0, 6.0);
    if (left - piece < 1.0) piece = left;  // no stub shorter than a metre at the end
    if (Straight(piece) < 0) {
      Rollback(*layout_, run_, mark);
      *this = saved;
      return false;
    }
    left -= piece;
  }
  return true;
}

double MepRunRouter::ElbowLeg(const Vector3d& toward) const {
  if (!size_.duct()) return size_.elbow_radius;
  return HalfAcross(size_, direction_, toward) + kDuctElbowLeg;
}

int MepRunRouter::Bend(const Vector3d& toward) {
  const Vector3d side = toward - toward.dot(direction_) * direction_;
  if (side.norm() < 1e-9) return -1;
  const Vector3d turn = side.normalized();
  const double leg_in = ElbowLeg(turn);
  // A duct's second leg: half its section across the first leg, plus the collar.
  const double leg_out = size_.duct() ? HalfAcross(size_, turn, direction_) + kDuctElbowLeg : leg_in;
  const Vector3d corner = position_ + leg_in * direction_;
  bim::DesignComponent c;
  c.kind = size_.duct() ? bim::DesignKind::kDuctFitting : bim::DesignKind::kPipeFitting;
  c.fitting = bim::FittingKind::kElbow;
  c.section = size_.section;
  c.start = c.end = corner;
  c.bend_radius = size_.duct() ? 0.0 : size_.elbow_radius;
  c.bend_angle = std::numbers::pi / 2;
  const Vector3d out = corner + leg_out * turn;
  c.ports = {MakePort(position_, -direction_), MakePort(out, turn)};
  const int index = Commit(std::move(c));
  if (index >= 0) {
    position_ = out;
    direction_ = turn;
  }
  return index;
}

int MepRunRouter::Reduce(const MepSize& to) {
  const double length = ConcentricReducerLength(size_, to);
  bim::DesignComponent c;
  c.kind = bim::DesignKind::kPipeFitting;
  c.fitting = bim::FittingKind::kReducer;
  c.section = size_.section;
  c.section2 = to.section;
  const Vector3d end = position_ + length * direction_;
  c.start = c.end = 0.5 * (position_ + end);
  c.ports = {MakePort(position_, -direction_), MakePort(end, direction_)};
  const int index = Commit(std::move(c));
  if (index >= 0) {
    position_ = end;
    size_ = to;
  }
  return index;
}

std::optional<MepRunRouter> MepRunRouter::Tee(const Vector3d& branch, const MepSize& branch_size) {
  const Vector3d side = branch - branch.dot(direction_) * direction_;
  if (side.norm() < 1e-9) return std::nullopt;
  const Vector3d out = side.normalized();
  // Pipes: B16.9 C for run and branch; ducts: the other's section plus a collar.
  const double half_run = size_.duct() ? HalfAcross(branch_size, out, direction_) + kDuctTeeCollar
                                       : size_.tee_centre_to_end;
  const double branch_length = size_.duct() ? HalfAcross(size_, direction_, out) + kDuctTeeCollar
                                            : size_.tee_centre_to_end;
  const Vector3d centre = position_ + half_run * direction_;
  bim::DesignComponent c;
  c.kind = size_.duct() ? bim::DesignKind::kDuctFitting : bim::DesignKind::kPipeFitting;
  c.fitting = bim::FittingKind::kTee;
  c.section = size_.section;
  c.section2 = branch_size.section;
  c.start = c.end = centre;
  c.ports = {MakePort(position_, -direction_), MakePort(centre + half_run * direction_, direction_),
             MakePort(centre + branch_length * out, out)};
  const int index = Commit(std::move(c));
  if (index < 0) return std::nullopt;
  position_ = centre + half_run * direction_;
  MepRunRouter branch_router(*layout_, run_, branch_size, centre + branch_length * out, out, false, index);
  branch_router.min_z_ = min_z_;
  return branch_router;
}

double MepRunRouter::FreeLength(double max_length) const {
  const auto clear = [&](double length) {
    bim::DesignComponent c;
    c.section = size_.section;
    c.start = position_;
    c.end = position_ + length * direction_;
    auto solids = bim::SolidsOf(c);
    return solids.ok() && Clear(bim::BoundsOf(*solids));
  };
  if (!clear(0.01)) return 0.0;
  if (clear(max_length)) return max_length;
  double lo = 0.01, hi = max_length;  // clear(lo), !clear(hi): boxes grow with length
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    (clear(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace asbuilt::synth
