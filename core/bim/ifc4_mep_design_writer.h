// Writes a DesignModel (pipes, ducts, their fittings, ports and
// connections, walls, columns, beams, slabs and hangers) as an IFC4 design
// file, by hand on Ifc4TextBuilder: the generated MEP ceiling's design IFC,
// and a way to turn any DesignModel into a file other tools open.
//
// Per component (geometry: mep_component_geometry.h):
//   IfcPipeSegment / IfcDuctSegment .RIGIDSEGMENT.: IfcExtrudedAreaSolid of an
//     IfcCircleProfileDef / IfcRectangleProfileDef along the axis
//   IfcPipeFitting / IfcDuctFitting .BEND.: round: IfcRevolvedAreaSolid of the
//     tube circle about the bend axis (bend radius, angle); rectangular
//     (mitred): two box extrusions
//   .JUNCTION.: run + branch extrusions; .TRANSITION.: IfcRevolvedAreaSolid of
//     the reducer's trapezoid half-section about its axis
//   one type object per kind and size (IfcPipeSegmentType, IfcPipeFittingType,
//   IfcDuctSegmentType, IfcDuctFittingType; IfcRelDefinesByType) carrying
//   Pset_PipeSegmentTypeCommon (NominalDiameter, OuterDiameter),
//   Pset_PipeFittingTypeCommon / Pset_PipeFittingTypeBend (BendAngle,
//   BendRadius), Pset_DuctSegmentTypeCommon (Shape, NominalDiameterOrWidth,
//   NominalHeight) or Pset_DuctFittingTypeCommon;
//   an occurrence pset Pset_AsBuiltDesign (Section, OuterDiameter or Width +
//   Height, the second section of tees/reducers, bend radius and angle);
//   one IfcDistributionPort per DesignPort (placement at the port relative to
//   the element, local Z = the port's outward direction; ports[0] .SINK., the
//   others .SOURCE.; PredefinedType .PIPE. or .DUCT.), nested in its element
//   in port order by one IfcRelNests; one IfcRelConnectsPorts per
//   DesignConnection between the two ports that coincide.
// Structure: kWall IfcWall .SOLIDWALL., kColumn IfcColumn .COLUMN., kBeam
// IfcBeam .BEAM., kSlab IfcSlab .FLOOR., kOther IfcBuildingElementProxy
// .USERDEFINED. with ObjectType 'hanger': each a box (IfcRectangleProfileDef
// extruded along the box's third axis). Everything is contained in the one
// storey.
//
// GlobalIds: a component's or element's guid is written as given when set
// (it must be a valid 22-character IFC GlobalId, unique), otherwise derived
// from info.project.guid_key and its index; ports, relations, types and psets are
// derived from the same key. Placements are local to info.project.origin (or the map
// conversion's), so a georeferenced design (x = 500000) keeps sub-mm
// coordinates; the output is a pure function of the input.
#pragma once

#include <string>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim/ifc4_text_builder.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcMepDesignInfo {
  IfcProjectInfo project;
  // Per component, same index as DesignModel::components (shorter or empty
  // entries: left out): the nominal size label ("NPS 4", "DN100", "600x300")
  // and, for round pipes, the nominal diameter in metres (NaN: left out),
  // written to the type psets and Pset_AsBuiltDesign.
  std::vector<std::string> nominal_size;
  std::vector<double> nominal_diameter_m;
};

// kInvalidArgument naming the component / element / connection for: no
// components, a component without a solid (SolidsOf), an invalid or
// duplicate GlobalId, a connection out of range, to itself, or between
// components without coinciding ports (within 1 mm), a structural box with a
// non-positive or non-finite extent or non-orthonormal axes, text that is not
// UTF-8, or a bad info (CheckProjectInfo).
//
// `written`, when given, receives the design as a correct IFC reader gives it
// back: schema "IFC4", length unit 1, ifc_type upper case, every step_id
// (components, ports, connections' IfcRelConnectsPorts, structure) and every
// derived guid filled in.
Result<std::string> WriteIfc4MepDesign(const DesignModel& design, const IfcMepDesignInfo& info,
                                       DesignModel* written = nullptr);

}  // namespace asbuilt::bim
