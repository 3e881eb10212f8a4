// The solid geometry a DesignComponent stands for, derived from its ports,
// sections and bend radius alone, so the IFC writer, the scene generator and
// any checker agree on one shape per component:
//
//   segment      round: a cylinder start..end; rectangular: a box start..end
//                (width along RectangularSectionFrame().width)
//   elbow        round: a torus arc of bend_radius from ports[0] to ports[1];
//                rectangular: a mitred elbow, two boxes meeting at the corner
//                (start = end): ports[0]..corner extended by half the section
//                across the bend, and corner..ports[1]
//   tee          run ports[0]..ports[1] (section), branch centre..ports[2]
//                (section2)
//   reducer      concentric frustum ports[0] (section) .. ports[1] (section2)
//
// Port convention (DesignPort): position on the component's end face centre,
// direction the outward unit axis (away from the component).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/bim/design_model.h"
#include "core/common/error.h"

namespace asbuilt::bim {

// Section axes of a rectangular duct along `axis` (unit): width horizontal
// (z x axis), height = axis x width (up for a horizontal duct); a vertical
// duct takes its width along x.
struct SectionFrame {
  Eigen::Vector3d width = Eigen::Vector3d::UnitY();
  Eigen::Vector3d height = Eigen::Vector3d::UnitZ();
};
SectionFrame RectangularSectionFrame(const Eigen::Vector3d& axis);

// A straight prismatic piece: a cylinder (round) or box (rectangular) from
// start to end. The box's width axis is `width_axis` (unit, perpendicular to
// the piece), which for duct pieces follows RectangularSectionFrame of the
// component's main axis so an elbow's legs keep the duct's orientation.
struct StraightPiece {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  DesignSection section;
  Eigen::Vector3d width_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector3d height_axis = Eigen::Vector3d::UnitZ();
};

// A round bend: the centre line leaves `start` along `start_tangent`, turns
// about the bend centre `centre` by `angle` (right-handed about `axis`).
struct BendPiece {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_tangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double bend_radius = 0.0;
  double tube_radius = 0.0;
  double angle = 0.0;
};

// A concentric cone frustum from `start` (radius_start) to `end`.
struct FrustumPiece {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double radius_start = 0.0;
  double radius_end = 0.0;
};

struct ComponentSolids {
  std::vector<StraightPiece> straights;
  std::vector<BendPiece> bends;
  std::vector<FrustumPiece> frustums;
};

// kInvalidArgument naming the component (guid or name) when its data do not
// make a solid: non-finite values, a zero-length segment, a missing or
// non-positive section, an elbow without two ports or without a bend radius
// (round), a tee without three ports, a reducer without two ports and
// section2, or ports that do not match the shape (parallel elbow ports).
Result<ComponentSolids> SolidsOf(const DesignComponent& component);

// Axis-aligned bounds of the solids (bends: sampled every 1/32 of the sweep,
// padded by the tube radius and the chord error).
Eigen::AlignedBox3d BoundsOf(const ComponentSolids& solids);

// The unsigned distance from p to the surface of the solids, for truth checks
// of scan points and meshes: round pieces are open tubes (a pipe's end is
// open), rectangular pieces closed boxes (a duct's blanked end; the end of a
// mitred elbow's first leg is the outer wall of its corner).
double DistanceToSolids(const ComponentSolids& solids, const Eigen::Vector3d& p);

}  // namespace asbuilt::bim
