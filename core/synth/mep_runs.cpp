#include "core/synth/mep_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/synth/mep_run_router.h"

namespace asbuilt::synth {

namespace {

using Eigen::AlignedBox3d;
using Eigen::Vector3d;

constexpr int kMaxRuns = 90;
constexpr int kLaneAttempts = 40;
constexpr double kMinMain = 5.0;        // shorter mains are not worth a run (small floors: half their extent)
constexpr double kTailRoom = 2.5;       // last tee this far before the main's end
constexpr double kWallGap = 0.6;        // first piece this far from the wall

std::string RunName(bool duct, int number) {
  char text[16];
  std::snprintf(text, sizeof text, "%s-%02d", duct ? "D" : "P", number);
  return text;
}

const MepSize& PickSize(const std::vector<MepSize>& sizes, size_t lo, size_t hi, Rng& rng) {
  hi = std::min(hi, sizes.size() - 1);
  lo = std::min(lo, hi);
  return sizes[lo + rng.UniformInt(hi - lo + 1)];
}

size_t IndexOf(const std::vector<MepSize>& sizes, const MepSize& s) {
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i].nominal == s.nominal) return i;
  }
  return 0;
}

class RunPlanner {
 public:
  RunPlanner(MepLayout& layout, int target, Rng& rng) : l_(layout), target_(target), rng_(rng) {}

  void Plan() {
    int pipes = 0, ducts = 0;
    for (int attempt = 0; attempt < kMaxRuns && Count() < target_ - 4; ++attempt) {
      const bool duct = attempt % 3 == 0;
      const int run = static_cast<int>(l_.runs.size());
      l_.runs.push_back({RunName(duct, duct ? ducts + 1 : pipes + 1), duct, {}, {}});
      const MepLayoutMark empty = Mark(l_, run);
      if (PlanRun(run, duct) && l_.runs.back().components.size() >= 3) {
        (duct ? ducts : pipes) += 1;
        continue;
      }
      Rollback(l_, run, empty);
      l_.runs.pop_back();
    }
  }

 private:
  int Count() const { return static_cast<int>(l_.design.components.size()); }
  int Budget() const { return target_ - Count(); }
  const std::vector<MepSize>& Sizes(bool duct) const { return duct ? MepDuctSizes() : MepPipeSizes(); }

  // Tries lanes until a main line fits; false when none does.
  bool PlanRun(int run, bool duct) {
    const std::vector<MepSize>& sizes = Sizes(duct);
    for (int lane = 0; lane < kLaneAttempts; ++lane) {
      const MepSize size = duct ? PickSize(sizes, 3, 6, rng_) : PickSize(sizes, 2, 6, rng_);
      const bool along_x = l_.width >= l_.depth ? rng_.Uniform() < 0.7 : rng_.Uniform() < 0.3;
      const double extent = along_x ? l_.width : l_.depth, across = along_x ? l_.depth : l_.width;
      const bool forward = rng_.Uniform() < 0.5;
      const double half_height = size.duct() ? 0.5 * size.section.height : size.section.radius;
      const double z_lo = l_.zone_bottom + half_height, z_hi = l_.zone_top - half_height;
      if (z_hi <= z_lo) continue;
      const double z = rng_.Uniform(z_lo, z_hi);
      const double lane_at = rng_.Uniform(0.8, across - 0.8);
      const double start_along = forward ? kWallGap + rng_.Uniform(0.0, 1.5) : extent - kWallGap - rng_.Uniform(0.0, 1.5);
      const Vector3d start = along_x ? Vector3d(start_along, lane_at, z) : Vector3d(lane_at, start_along, z);
      const Vector3d dir = (along_x ? Vector3d::UnitX() : Vector3d::UnitY()) * (forward ? 1.0 : -1.0);
      MepRunRouter main(l_, run, size, start, dir, true);
      const double length = main.FreeLength(extent - 2 * kWallGap);
      if (length < std::min(kMinMain, 0.5 * extent)) continue;
      return BuildMain(run, main, length);
    }
    return false;
  }

  bool BuildMain(int run, MepRunRouter& main, double length) {
    const Vector3d start = main.position();
    const auto travelled = [&] { return (main.position() - start).dot(main.direction()); };
    double next_tee = rng_.Uniform(2.0, 4.0);
    int tees = 0;
    bool reduced = false;
    const Vector3d side = Vector3d::UnitZ().cross(main.direction());
    while (next_tee < length - kTailRoom && Budget() > 6) {
      if (!main.Straights(next_tee - travelled(), rng_)) return !l_.runs[static_cast<size_t>(run)].components.empty();
      TryTeeWithBranch(run, main, rng_.Uniform() < 0.5 ? side : Vector3d(-side));
      ++tees;
      if (!main.size().duct() && !reduced && tees >= 1 && rng_.Uniform() < 0.6) reduced = TryReduce(main);
      next_tee = std::max(next_tee + rng_.Uniform(2.5, 4.5), travelled() + 1.5);
    }
    // The tail: an elbow and a last straight when they fit, else straight on.
    const Vector3d turn = rng_.Uniform() < 0.5 ? side : Vector3d(-side);
    const double leg = main.ElbowLeg(turn);
    const double straight = length - travelled() - leg;
    if (straight > 0.5 && main.Straights(straight, rng_)) {
      const MepRunRouter before = main;
      const MepLayoutMark mark = Mark(l_, run);
      if (main.Bend(turn) >= 0) {
        const double tail = main.FreeLength(rng_.Uniform(1.0, 2.0));
        if (tail >= 0.6 && main.Straight(tail) >= 0) return true;
      }
      Rollback(l_, run, mark);
      main = before;
      const double rest = length - travelled();
      if (rest > 0.3) main.Straight(rest);
    }
    return true;
  }

  bool TryReduce(MepRunRouter& main) {
    const std::vector<MepSize>& sizes = Sizes(false);
    const size_t i = IndexOf(sizes, main.size());
    if (i == 0) return false;
    return main.Reduce(sizes[i - 1]) >= 0;
  }

  MepSize BranchSize(const MepSize& run_size) {
    const std::vector<MepSize>& sizes = Sizes(run_size.duct());
    const size_t i = IndexOf(sizes, run_size);
    if (!run_size.duct()) {
      if (i == 0 || rng_.Uniform() < 0.4) return run_size;  // an equal tee
      return sizes[i - 1 - rng_.UniformInt(std::min<size_t>(2, i))];
    }
    std::vector<const MepSize*> smaller;
    for (const auto& s : sizes) {
      if (s.section.width < run_size.section.width && s.section.height <= run_size.section.height) smaller.push_back(&s);
    }
    return smaller.empty() ? run_size : *smaller[rng_.UniformInt(smaller.size())];
  }

  // A tee and its branch; nothing is added when the branch has no room.
  void TryTeeWithBranch(int run, MepRunRouter& main, const Vector3d& side) {
    const MepRunRouter before = main;
    const MepLayoutMark mark = Mark(l_, run);
    const MepSize branch_size = BranchSize(main.size());
    auto branch = main.Tee(side, branch_size);
    if (branch && BuildBranch(run, *branch, main.direction())) return;
    Rollback(l_, run, mark);
    main = before;
  }

  bool BuildBranch(int run, MepRunRouter& branch, const Vector3d& main_direction) {
    double first = branch.FreeLength(rng_.Uniform(1.5, 4.0));
    if (first < 1.0) return false;
    const bool reduce = !branch.size().duct() && rng_.Uniform() < 0.3 && IndexOf(MepPipeSizes(), branch.size()) > 0;
    const bool turn = rng_.Uniform() < 0.6;
    if (turn) first -= branch.ElbowLeg(main_direction) + 0.3;
    if (first < 0.8 || branch.Straight(first) < 0) return false;
    if (reduce && Budget() > 3) {
      const size_t i = IndexOf(MepPipeSizes(), branch.size());
      if (branch.Reduce(MepPipeSizes()[i - 1]) >= 0) {
        const double piece = branch.FreeLength(rng_.Uniform(0.8, 1.5));
        if (piece >= 0.5) branch.Straight(piece);
      }
    }
    if (turn && Budget() > 2) {
      const Vector3d toward = rng_.Uniform() < 0.5 ? main_direction : Vector3d(-main_direction);
      const MepLayoutMark mark = Mark(l_, run);
      const MepRunRouter before = branch;
      if (branch.Bend(toward) >= 0) {
        const double tail = branch.FreeLength(rng_.Uniform(1.0, 1.8));
        if (tail >= 0.6 && branch.Straight(tail) >= 0) {
          TryDrop(run, branch);
          return true;
        }
        Rollback(l_, run, mark);
        branch = before;
      }
    }
    TryDrop(run, branch);
    return true;
  }

  // Some pipe branches end in a drop: a vertical elbow and a riser down to
  // a connection point below the MEP zone (above the scanners' heads).
  void TryDrop(int run, MepRunRouter& branch) {
    if (branch.size().duct() || Budget() <= 2 || rng_.Uniform() >= 0.3) return;
    const MepLayoutMark mark = Mark(l_, run);
    const MepRunRouter before = branch;
    branch.AllowDownTo(std::max(2.0, l_.zone_bottom - 0.8));
    if (branch.Bend(-Vector3d::UnitZ()) >= 0) {
      const double drop = branch.FreeLength(rng_.Uniform(0.4, 0.9));
      if (drop >= 0.3 && branch.Straight(drop) >= 0) return;
    }
    Rollback(l_, run, mark);
    branch = before;
  }

  MepLayout& l_;
  int target_;
  Rng& rng_;
};

}  // namespace

void PlanMepRuns(MepLayout& layout, int target_components, Rng& rng) {
  RunPlanner(layout, target_components, rng).Plan();
}

void PlanMepHangers(MepLayout& layout, Rng& rng) {
  for (size_t i = 0; i < layout.design.components.size(); ++i) {
    const bim::DesignComponent& c = layout.design.components[i];
    if (c.fitting != bim::FittingKind::kNone) continue;
    const Vector3d axis = c.end - c.start;
    const double length = axis.norm();
    if (std::abs(axis.z()) > 1e-6 * length || length < 0.8) continue;
    const bool duct = c.section.shape == bim::SectionShape::kRectangular;
    const double spacing = duct ? rng.Uniform(1.5, 2.5) : rng.Uniform(2.0, 3.0);
    for (double along = std::min(0.5 * length, rng.Uniform(0.4, std::max(0.41, spacing))); along < length - 0.3;
         along += spacing) {
      bool clear = true;
      for (const auto& box : HangerBoxes(layout, c, along)) {
        const AlignedBox3d b = BoxOf(box);
        for (size_t k = 0; k < layout.component_box.size() && clear; ++k) {
          if (layout.component_run[k] != layout.component_run[i] &&
              layout.component_box[k].intersects(AlignedBox3d(b.min() - Vector3d::Constant(0.1),
                                                              b.max() + Vector3d::Constant(0.1)))) {
            clear = false;
          }
        }
      }
      if (clear) layout.hangers.push_back({static_cast<int>(i), along});
    }
  }
}

}  // namespace asbuilt::synth
