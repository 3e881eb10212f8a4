#include "core/synth/mep_as_built.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>

#include "core/bim/mep_component_geometry.h"
#include "core/synth/mep_sizes.h"

namespace asbuilt::synth {

namespace {

using Eigen::AlignedBox3d;
using Eigen::Vector3d;

constexpr double kMovedShare = 0.4;  // of the runs that may move

AlignedBox3d Shifted(const AlignedBox3d& b, const Vector3d& by) { return AlignedBox3d(b.min() + by, b.max() + by); }

AlignedBox3d Grown(const AlignedBox3d& b, double by) {
  return AlignedBox3d(b.min() - Vector3d::Constant(by), b.max() + Vector3d::Constant(by));
}

class Deviator {
 public:
  Deviator(const MepLayout& layout, const MepCeilingOptions& o, Rng& rng) : l_(layout), o_(o), rng_(rng) {}

  Result<MepAsBuilt> Run() {
    for (size_t i = 0; i < l_.design.components.size(); ++i) {
      out_.components.push_back({l_.design.components[i], MepTruthStatus::kAsDesigned, static_cast<int>(i),
                                 l_.component_run[i], l_.nominal[i]});
    }
    out_.run_shift.assign(l_.runs.size(), Vector3d::Zero());
    if (o_.reroute && !Reroute()) return MakeError(ErrorCode::kInternal, "mep ceiling: no pipe run has room for a reroute");
    ShiftRuns();
    if (o_.missing && !MakeMissing()) return MakeError(ErrorCode::kInternal, "mep ceiling: no segment to leave out");
    InstallHangers();
    if (o_.extra && !AddExtraSegment()) return MakeError(ErrorCode::kInternal, "mep ceiling: no room for the extra segment");
    return std::move(out_);
  }

 private:
  bool ClearOfStructure(const AlignedBox3d& box, double gap) const {
    return std::none_of(l_.obstacles.begin(), l_.obstacles.end(),
                        [&](const AlignedBox3d& o) { return o.intersects(Grown(box, gap)); });
  }
  bool ClearOfOtherRuns(const AlignedBox3d& box, int run, double gap) const {
    for (size_t i = 0; i < out_.components.size(); ++i) {
      const auto& c = out_.components[i];
      if (c.run == run && run >= 0) continue;
      if (c.status == MepTruthStatus::kMissing) continue;
      auto solids = bim::SolidsOf(c.geometry);
      if (solids && bim::BoundsOf(*solids).intersects(Grown(box, gap))) return false;
    }
    return true;
  }

  // Components reachable from `from` without passing through `blocked`.
  std::vector<int> Downstream(int from, int blocked) const {
    std::vector<int> stack{from}, found;
    std::set<int> seen{from, blocked};
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      found.push_back(c);
      for (const auto& e : l_.design.connections) {
        for (const auto& [a, b] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
          if (a == c && seen.insert(b).second) stack.push_back(b);
        }
      }
    }
    return found;
  }

  struct Joint {
    int run = -1, before = -1, after = -1;
    std::vector<int> downstream;
  };

  // A joint between two collinear main segments, over all pipe runs, with
  // the smallest downstream part of at least three components.
  std::optional<Joint> FindJoint() const {
    std::optional<Joint> best;
    for (size_t r = 0; r < l_.runs.size(); ++r) {
      const MepRun& run = l_.runs[r];
      if (run.duct) continue;
      for (size_t k = 0; k + 1 < run.main_line.size(); ++k) {
        const int a = run.main_line[k], b = run.main_line[k + 1];
        const auto& ca = l_.design.components[static_cast<size_t>(a)];
        const auto& cb = l_.design.components[static_cast<size_t>(b)];
        if (ca.fitting != bim::FittingKind::kNone || cb.fitting != bim::FittingKind::kNone) continue;
        const double radius = ElbowRadius(a);
        if ((ca.end - ca.start).norm() < radius + 0.4 || (cb.end - cb.start).norm() < radius + 0.4) continue;
        Joint j{static_cast<int>(r), a, b, Downstream(b, a)};
        // The smallest part that still turns a corner (the tail elbow and
        // beyond), so the reroute moves a few components, not half a run.
        const auto rank = [](const Joint& x) { return x.downstream.size() >= 3 ? x.downstream.size() : 1000 - x.downstream.size(); };
        if (!best || rank(j) < rank(*best)) best = j;
      }
    }
    return best;
  }

  double ElbowRadius(int component) const {
    for (const auto& s : MepPipeSizes()) {
      if (s.nominal == l_.nominal[static_cast<size_t>(component)]) return s.elbow_radius;
    }
    return 3.0 * l_.design.components[static_cast<size_t>(component)].section.radius;
  }

  bool Reroute() {
    const auto joint = FindJoint();
    if (!joint) return false;
    const auto& before = l_.design.components[static_cast<size_t>(joint->before)];
    const double radius = ElbowRadius(joint->before);
    const Vector3d d = (before.end - before.start).normalized();
    const Vector3d b = before.end;
    const Vector3d z = Vector3d::UnitZ();
    for (int attempt = 0; attempt < 8; ++attempt) {
      const double drop = 2.0 * radius + rng_.Uniform(0.15, 0.3);
      if (!RerouteFits(*joint, drop)) continue;
      for (int i : joint->downstream) {
        out_.components[static_cast<size_t>(i)].status = MepTruthStatus::kRerouted;
        TranslateComponent(out_.components[static_cast<size_t>(i)].geometry, -drop * z);
      }
      auto& first = out_.components[static_cast<size_t>(joint->before)];
      first.status = MepTruthStatus::kRerouted;
      first.geometry.end = b - radius * d;
      first.geometry.ports[1].position = first.geometry.end;
      auto& next = out_.components[static_cast<size_t>(joint->after)].geometry;
      next.start = b - drop * z + radius * d;
      next.ports[0].position = next.start;
      AddRerouteExtras(*joint, b, d, radius, drop);
      out_.rerouted_run = joint->run;
      return true;
    }
    return false;
  }

  bool RerouteFits(const Joint& j, double drop) const {
    const Vector3d down(0, 0, -drop);
    for (int i : j.downstream) {
      const AlignedBox3d box = Shifted(l_.component_box[static_cast<size_t>(i)], down);
      if (!ClearOfStructure(box, 0.05) || !ClearOfOtherRuns(box, j.run, 0.1)) return false;
    }
    const auto& c = l_.design.components[static_cast<size_t>(j.before)];
    const double r = c.section.radius;
    const AlignedBox3d riser(c.end - Vector3d(r, r, drop + r), c.end + Vector3d(r, r, r));
    return ClearOfStructure(riser, 0.05) && ClearOfOtherRuns(riser, j.run, 0.1);
  }

  void AddRerouteExtras(const Joint& j, const Vector3d& b, const Vector3d& d, double radius, double drop) {
    const auto& c = l_.design.components[static_cast<size_t>(j.before)];
    const Vector3d z = Vector3d::UnitZ();
    const std::string& nominal = l_.nominal[static_cast<size_t>(j.before)];
    const auto elbow = [&](const Vector3d& corner, const Vector3d& in, const Vector3d& out) {
      bim::DesignComponent e;
      e.kind = bim::DesignKind::kPipeFitting;
      e.fitting = bim::FittingKind::kElbow;
      e.section = c.section;
      e.start = e.end = corner;
      e.bend_radius = radius;
      e.bend_angle = std::numbers::pi / 2;
      e.ports = {MakePort(corner - radius * in, -in), MakePort(corner + radius * out, out)};
      e.name = l_.runs[static_cast<size_t>(j.run)].name + " reroute elbow";
      out_.components.push_back({e, MepTruthStatus::kExtra, -1, j.run, nominal});
    };
    elbow(b, d, -z);
    bim::DesignComponent riser;
    riser.kind = bim::DesignKind::kPipeSegment;
    riser.section = c.section;
    riser.start = b - radius * z;
    riser.end = b - (drop - radius) * z;
    riser.ports = {MakePort(riser.start, z), MakePort(riser.end, -z)};
    riser.name = l_.runs[static_cast<size_t>(j.run)].name + " reroute drop";
    out_.components.push_back({riser, MepTruthStatus::kExtra, -1, j.run, nominal});
    elbow(b - drop * z, -z, d);
  }

  // A rigid shift: mostly horizontal for even picks, mostly vertical for odd.
  std::optional<Vector3d> ShiftFor(int run, bool vertical) {
    std::vector<AlignedBox3d> boxes;
    for (const auto& c : out_.components) {
      auto solids = bim::SolidsOf(c.geometry);
      boxes.push_back(solids ? bim::BoundsOf(*solids) : AlignedBox3d());
    }
    for (int attempt = 0; attempt < 24; ++attempt) {
      const double magnitude = rng_.Uniform(o_.min_shift_m, o_.max_shift_m);
      const double azimuth = rng_.Uniform(0.0, 2.0 * std::numbers::pi);
      double elevation = vertical ? rng_.Uniform(0.9, 1.35) : rng_.Uniform(-0.35, 0.35);
      if (rng_.Uniform() < 0.5) elevation = -elevation;
      const Vector3d shift = magnitude * Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      bool fits = true;
      for (size_t i = 0; i < out_.components.size() && fits; ++i) {
        if (out_.components[i].run != run) continue;
        const AlignedBox3d moved = Shifted(boxes[i], shift);
        fits = ClearOfStructure(moved, 0.02);
        for (size_t k = 0; k < boxes.size() && fits; ++k) {
          fits = out_.components[k].run == run || !boxes[k].intersects(Grown(moved, 0.02));
        }
      }
      if (fits) return shift;
    }
    return std::nullopt;
  }

  void ShiftRuns() {
    if (!(o_.max_shift_m > 0)) return;
    std::vector<int> candidates;
    for (size_t r = 0; r < l_.runs.size(); ++r) {
      if (static_cast<int>(r) != out_.rerouted_run) candidates.push_back(static_cast<int>(r));
    }
    // A seeded shuffle, then the first share of them.
    for (size_t i = candidates.size(); i > 1; --i) std::swap(candidates[i - 1], candidates[rng_.UniformInt(i)]);
    const size_t moved = std::max<size_t>(std::min<size_t>(2, candidates.size()),
                                          static_cast<size_t>(std::lround(kMovedShare * candidates.size())));
    int picked = 0;
    for (size_t k = 0; k < candidates.size() && static_cast<size_t>(picked) < moved; ++k) {
      const int run = candidates[k];
      const auto shift = ShiftFor(run, picked % 2 == 1);
      if (!shift) continue;
      ++picked;
      out_.run_shift[static_cast<size_t>(run)] = *shift;
      for (auto& c : out_.components) {
        if (c.run != run) continue;
        TranslateComponent(c.geometry, *shift);
        c.status = MepTruthStatus::kMoved;
      }
    }
  }

  // An interior segment of a main that was not rerouted.
  bool MakeMissing() {
    std::vector<int> candidates;
    for (size_t r = 0; r < l_.runs.size(); ++r) {
      if (static_cast<int>(r) == out_.rerouted_run) continue;
      const auto& main = l_.runs[r].main_line;
      for (size_t k = 1; k + 1 < main.size(); ++k) {
        if (l_.design.components[static_cast<size_t>(main[k])].fitting == bim::FittingKind::kNone) {
          candidates.push_back(main[k]);
        }
      }
    }
    if (candidates.empty()) return false;
    out_.missing = candidates[rng_.UniformInt(candidates.size())];
    auto& c = out_.components[static_cast<size_t>(out_.missing)];
    c.status = MepTruthStatus::kMissing;
    c.geometry = l_.design.components[static_cast<size_t>(out_.missing)];
    return true;
  }

  // Design hangers follow their segment as built; a hanger whose point is no
  // longer on the (shortened) segment, or whose rod a shifted run now
  // crosses, was not installed.
  void InstallHangers() {
    std::vector<AlignedBox3d> installed;
    for (const auto& c : out_.components) {
      auto solids = bim::SolidsOf(c.geometry);
      installed.push_back(solids && c.status != MepTruthStatus::kMissing ? bim::BoundsOf(*solids) : AlignedBox3d());
    }
    const auto crosses_other_run = [&](const bim::StructuralElement& box, int run) {
      const AlignedBox3d b = Grown(BoxOf(box), 0.01);
      for (size_t i = 0; i < installed.size(); ++i) {
        if (out_.components[i].run != run && installed[i].intersects(b)) return true;
      }
      return false;
    };
    for (const MepHanger& h : l_.hangers) {
      const auto& design = l_.design.components[static_cast<size_t>(h.component)];
      const auto& built = out_.components[static_cast<size_t>(h.component)].geometry;
      const Vector3d d = (design.end - design.start).normalized();
      const Vector3d moved = built.start - design.start;
      const Vector3d point = design.start + h.along * d + (moved - moved.dot(d) * d);
      const double along = (point - built.start).dot(d);
      if (along < 0.1 || along > (built.end - built.start).norm() - 0.1) continue;
      const auto boxes = HangerBoxes(l_, built, along);
      const int run = out_.components[static_cast<size_t>(h.component)].run;
      if (std::any_of(boxes.begin(), boxes.end(), [&](const auto& b) { return crosses_other_run(b, run); })) continue;
      out_.hangers.insert(out_.hangers.end(), boxes.begin(), boxes.end());
    }
  }

  bool AddExtraSegment() {
    const MepSize& size = MepPipeSizes()[rng_.UniformInt(3)];
    for (int attempt = 0; attempt < 500; ++attempt) {
      const bool along_x = rng_.Uniform() < 0.5;
      const Vector3d d = along_x ? Vector3d::UnitX() : Vector3d::UnitY();
      const double length = rng_.Uniform(1.5, 3.0);
      const double r = size.section.radius;
      const Vector3d start(rng_.Uniform(0.5, l_.width - 0.5 - (along_x ? length : 0.0)),
                           rng_.Uniform(0.5, l_.depth - 0.5 - (along_x ? 0.0 : length)),
                           rng_.Uniform(l_.zone_bottom + r, l_.zone_top - r));
      bim::DesignComponent c;
      c.kind = bim::DesignKind::kPipeSegment;
      c.section = size.section;
      c.start = start;
      c.end = start + length * d;
      c.ports = {MakePort(c.start, -d), MakePort(c.end, d)};
      c.name = "extra pipe";
      auto solids = bim::SolidsOf(c);
      if (!solids) return false;
      const AlignedBox3d box = bim::BoundsOf(*solids);
      if (!ClearOfStructure(box, 0.15) || !ClearOfOtherRuns(box, -1, 0.3)) continue;
      const bool clear_of_hangers = std::none_of(out_.hangers.begin(), out_.hangers.end(), [&](const auto& h) {
        return BoxOf(h).intersects(Grown(box, 0.05));
      });
      if (!clear_of_hangers) continue;
      std::vector<bim::StructuralElement> rods;
      for (double along : {0.3 * length, 0.75 * length}) {
        for (auto& b : HangerBoxes(l_, c, along)) rods.push_back(b);
      }
      const bool rods_clear = std::all_of(rods.begin(), rods.end(),
                                          [&](const auto& b) { return ClearOfOtherRuns(BoxOf(b), -1, 0.05); });
      if (!rods_clear) continue;
      out_.components.push_back({c, MepTruthStatus::kExtra, -1, -1, size.nominal});
      out_.hangers.insert(out_.hangers.end(), rods.begin(), rods.end());
      return true;
    }
    return false;
  }

  const MepLayout& l_;
  const MepCeilingOptions& o_;
  Rng& rng_;
  MepAsBuilt out_;
};

}  // namespace

Result<MepAsBuilt> ApplyMepDeviations(const MepLayout& layout, const MepCeilingOptions& options, Rng& rng) {
  return Deviator(layout, options, rng).Run();
}

}  // namespace asbuilt::synth
