// Lays out one MEP run piece by piece as design components (the way the
// pipe rack's PipeRouter lays out scene objects): straights, 90-degree
// elbows, concentric reducers and tees, each with its ports, connected to
// the previous piece, in MepLayout's local frame. Every piece is checked
// against the structure, the other runs and the MEP zone before it is added
// (a refused piece adds nothing), and a whole attempt can be taken back with
// Mark / Rollback.
#pragma once

#include <optional>

#include "core/synth/mep_layout.h"
#include "core/synth/mep_sizes.h"
#include "core/synth/rng.h"

namespace asbuilt::synth {

struct MepLayoutMark {
  size_t components = 0, connections = 0;
  size_t run_components = 0, run_main = 0;
};
MepLayoutMark Mark(const MepLayout& layout, int run);
void Rollback(MepLayout& layout, int run, const MepLayoutMark& mark);

class MepRunRouter {
 public:
  MepRunRouter(MepLayout& layout, int run, MepSize size, const Eigen::Vector3d& start,
               const Eigen::Vector3d& direction, bool main_line, int previous = -1);

  // Each returns the new component's index, or -1 (nothing added) when the
  // piece would not stay clear.
  int Straight(double length);
  // Straights of stock lengths (3..6 m pipes, 2..4 m ducts) covering
  // `length`; false (and nothing added) when any of them is refused.
  bool Straights(double length, Rng& rng);
  // Turns 90 degrees towards `toward` (perpendicular to the run).
  int Bend(const Eigen::Vector3d& toward);
  int Reduce(const MepSize& to);
  // The run continues through the tee (this router advances); the returned
  // router starts at the branch port heading along `branch`.
  std::optional<MepRunRouter> Tee(const Eigen::Vector3d& branch, const MepSize& branch_size);

  // Lets the following pieces reach down to `z` (a drop below the MEP zone
  // to a connection point); the zone's bottom by default.
  void AllowDownTo(double z) { min_z_ = z; }

  // The longest straight (<= max_length) from here that stays clear.
  double FreeLength(double max_length) const;
  // Distance from the current point to the port after an elbow of this size.
  double ElbowLeg(const Eigen::Vector3d& toward) const;

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& direction() const { return direction_; }
  const MepSize& size() const { return size_; }
  int last() const { return previous_; }

 private:
  bool Clear(const Eigen::AlignedBox3d& box) const;
  int Commit(bim::DesignComponent c);

  MepLayout* layout_;
  int run_;
  MepSize size_;
  Eigen::Vector3d position_, direction_;
  bool main_line_;
  int previous_;
  double min_z_;
};

}  // namespace asbuilt::synth
