// Lays out a pipe line piece by piece, the way an isometric drawing reads:
// straight runs, long-radius elbows, reducers, flange joints and tees, each
// a scene object with its truth, joined to the previous piece.
//
// Fitting dimensions follow ASME B16.9 / B16.5 class 150 closely enough for
// geometry tests (see each method); they are not a fabrication reference.
#pragma once

#include <string>

#include "core/catalog/pipe_catalog.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

class PipeRouter {
 public:
  PipeRouter(Scene& scene, std::string line, catalog::PipeSize size, const Eigen::Vector3d& start,
             const Eigen::Vector3d& direction, Material material, int32_t previous = kNoObject);

  // A straight pipe of `length` metres.
  Result<int32_t> Straight(double length);
  // A long-radius elbow turning by angle_rad towards `toward` (its part
  // perpendicular to the current direction). Centre-line radius 1.5 x the
  // nominal size (B16.9 LR), at least the outside diameter.
  Result<int32_t> Bend(const Eigen::Vector3d& toward, double angle_rad);
  // A concentric reducer to `to`; length 0.05 m + 0.5 x the larger outside
  // diameter (B16.9 H, within ~10%).
  Result<int32_t> Reduce(const catalog::PipeSize& to);
  // Two weld-neck flanges face to face (hub + disk each); returns the second.
  Result<int32_t> FlangePair();
  // An equal tee: the run continues through it (this router advances), and
  // the returned router starts at the branch end, heading along `branch`.
  Result<PipeRouter> Tee(const Eigen::Vector3d& branch);

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& direction() const { return direction_; }
  const catalog::PipeSize& size() const { return size_; }
  double radius() const { return 0.5 * size_.outside_diameter_m; }
  int32_t last() const { return previous_; }

  static double BendRadius(const catalog::PipeSize& size);
  static double TeeCentreToEnd(const catalog::PipeSize& size);

 private:
  int32_t NewObject(ObjectType type, const std::string& what);
  void Link(int32_t id);

  Scene* scene_;
  std::string line_;
  catalog::PipeSize size_;
  Eigen::Vector3d position_, direction_;
  Material material_;
  int32_t previous_;
  int pieces_ = 0;
};

}  // namespace asbuilt::synth
