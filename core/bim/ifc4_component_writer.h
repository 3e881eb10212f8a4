// Writes one measured precast component as an IFC4 file: an IfcBeam
// (PredefinedType USERDEFINED, ObjectType e.g. "bent cap") whose body is an
// IfcFaceBasedSurfaceModel of its measured faces (IfcPolyLoop boundaries,
// the as-built geometry; a face seen only down to the ground ends there),
// with a property set of the measured overall dimensions. Same project
// structure, georeferencing and determinism as ifc4_pipe_writer.h (whose
// IfcProjectInfo it takes): placements local to info.origin, GlobalIds from
// info.guid_key, reals that read back exactly.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/bim/ifc4_pipe_writer.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcComponent {
  std::string id = "component";              // IfcBeam.Name
  std::string object_type = "precast component";
  std::vector<std::vector<Eigen::Vector3d>> faces;  // GLOBAL vertices, counter-clockwise outward, >= 3 each
  std::vector<std::pair<std::string, double>> lengths;  // measured dimensions for the property set (m)
  bool partial = false;                             // the measurement tree did not close
};

// kInvalidArgument for no faces, a face of fewer than 3 vertices or a
// non-finite one, a non-finite or negative length, invalid UTF-8 text.
Result<std::string> Ifc4ComponentText(const IfcComponent& component, const IfcProjectInfo& info);

}  // namespace asbuilt::bim
