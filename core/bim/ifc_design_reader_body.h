// An element's body geometry as the IFC reader interprets it: extrusions
// (axis + profile: round, hollow round, rectangle, hollow rectangle),
// revolutions (bends: end centres, bend radius and angle), straight swept
// disks, and every vertex of faceted / triangulated / surface-model /
// bounding-box bodies (for PCA sizes and adjacency boxes). Mapped items
// (with their transformation operators) and boolean first operands are
// followed. All in global metres. Internal to ifc_design_reader*.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim/ifc_design_reader_frames.h"

namespace asbuilt::bim {

struct BodyExtrusion {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // profile centre at the start face
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  DesignSection section;                             // kUnknown for arbitrary profiles
  Eigen::Vector3d width_axis = Eigen::Vector3d::Zero();  // rectangular: the width's global direction
  double area = 0.0;                                 // profile bounding area (m2), to pick the main solid
};

struct BodyRevolution {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // section centres at both ends
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  Eigen::Vector3d corner = Eigen::Vector3d::Zero();  // where the end tangents meet (the elbow's centre)
  DesignSection section;
  double bend_radius = 0.0;  // centre-line radius, m
  double angle = 0.0;        // rad
};

// A full turn about an axis the profile touches (a reducer's trapezoid
// half-section, a cap): a body of revolution along its axis, no bend.
struct BodyAxisymmetric {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // axis ends (the profile's extent along the axis)
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double radius_start = 0.0;  // largest radius at each end
  double radius_end = 0.0;
};

struct BodyGeometry {
  std::vector<BodyExtrusion> extrusions;
  std::vector<BodyRevolution> revolutions;
  std::vector<BodyAxisymmetric> axisymmetric;
  std::vector<Eigen::Vector3d> points;  // vertices / outline samples of every item, global
  int uninterpreted_items = 0;          // item kinds the reader does not know (counted, not fatal)
  bool empty() const { return extrusions.empty() && revolutions.empty() && axisymmetric.empty() && points.empty(); }
};

// The body of an IfcProductDefinitionShape placed by `object` (the
// element's global frame). Representations named Body (or of a solid /
// surface type) first; BoundingBox / Box only when nothing else gives
// geometry. Errors only for malformed instances on the way.
Result<BodyGeometry> ReadBody(const IfcModelView& view, int64_t product_shape, const Eigen::Affine3d& object);

}  // namespace asbuilt::bim
