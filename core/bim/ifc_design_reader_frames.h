// The IFC reader's view of a parsed STEP file: cached instance arguments
// with typed accessors, the project's length and angle units, the map
// conversion, and IfcLocalPlacement chains composed in double precision
// into global metres (a georeferenced site keeps its large coordinates to
// well below a millimetre). Internal to ifc_design_reader*.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/bim/step21_file.h"
#include "core/common/error.h"

namespace asbuilt::bim {

using Args = std::vector<StepValue>;

class IfcModelView {
 public:
  explicit IfcModelView(const Step21File& file) : file_(file) {}

  const Step21File& file() const { return file_; }
  // Upper-case type of #id; empty when there is no such (simple) instance.
  const std::string& TypeOf(int64_t id) const;
  // Arguments of #id, parsed once. Fails for a missing, complex or malformed
  // instance, or (with `types`) one of another type.
  Result<const Args*> Get(int64_t id, std::initializer_list<std::string_view> types = {}) const;
  // kInvalidData "<file>: #id (TYPE, line N): why".
  Error Bad(int64_t id, const std::string& why) const;

  // Reads the IfcProject's units and any IfcMapConversion. Call once first.
  Status LoadUnitsAndMap();
  double length_unit_m() const { return length_unit_; }
  double angle_unit_rad() const { return angle_unit_; }
  bool georeferenced() const { return georeferenced_; }
  // Model (engineering) frame -> global: the map conversion, else identity.
  const Eigen::Affine3d& map() const { return map_; }

  // IfcCartesianPoint in metres (2D points get z = 0); IfcDirection unit vector.
  Result<Eigen::Vector3d> Point(int64_t id) const;
  Result<Eigen::Vector3d> Direction(int64_t id) const;
  // IfcAxis2Placement3D / 2D (metres), with IFC's default axes.
  Result<Eigen::Affine3d> Axis2Placement(int64_t id) const;
  // IfcCartesianTransformationOperator3D/2D (+ non-uniform): axes scaled.
  Result<Eigen::Affine3d> TransformationOperator(int64_t id) const;
  // An IfcLocalPlacement chain up to its root, then the map conversion:
  // object frame -> global (map) metres. Memoised; cycles are errors.
  Result<Eigen::Affine3d> ObjectPlacement(int64_t id) const;

  // A numeric argument in model length units -> metres.
  Result<double> Length(int64_t id, const Args& a, size_t index) const;
  Result<double> Number(int64_t id, const Args& a, size_t index) const;
  Result<int64_t> Ref(int64_t id, const Args& a, size_t index) const;
  // Refs of a list argument (an unset argument gives an empty list).
  Result<std::vector<int64_t>> RefList(int64_t id, const Args& a, size_t index) const;

 private:
  const Step21File& file_;
  mutable std::unordered_map<int64_t, Args> args_;
  mutable std::unordered_map<int64_t, Eigen::Affine3d> placements_;
  double length_unit_ = 1.0;
  double angle_unit_ = 1.0;
  bool georeferenced_ = false;
  Eigen::Affine3d map_ = Eigen::Affine3d::Identity();

  Result<double> UnitFactor(int64_t unit_id, int depth) const;
  Status LoadMapConversion();
  Result<Eigen::Affine3d> PlacementChain(int64_t id, int depth) const;
};

// Orthonormal frame from a Z axis and an X reference (IFC's rules: X is the
// reference projected off Z; a reference parallel to Z picks another axis).
Eigen::Matrix3d FrameFromAxes(const Eigen::Vector3d& z, const Eigen::Vector3d& x_ref);

}  // namespace asbuilt::bim
