// Reads the as-designed MEP model (design_model.h) out of an IFC2X3 or IFC4
// file through the lossless STEP-21 layer (step21_file.h), so the same
// parsed file can later be written back with updates (ifc_update_writer.h).
//
// What is read (docs/bim-ifc.md has the details):
// - pipe and duct segments and fittings: IfcPipeSegment, IfcPipeFitting,
//   IfcDuctSegment, IfcDuctFitting, and IfcFlowSegment / IfcFlowFitting
//   classified by their type object (IfcRelDefinesByType -> IfcPipeSegmentType,
//   IfcDuctFittingType, ...); cable and other flow segments are not pipes;
// - placements (IfcLocalPlacement chains in double, IfcMapConversion),
//   length and plane-angle units;
// - axes and sizes from the body: extrusions of round / rectangular (hollow)
//   profiles, revolved bends (bend radius and angle), mapped items, faceted /
//   tessellated bodies by PCA; Pset OuterDiameter / NominalDiameter when the
//   body gives no size;
// - ports (IfcDistributionPort via IfcRelConnectsPortToElement or IfcRelNests)
//   and IfcRelConnectsPorts -> DesignConnection kPorts; free ends completed by
//   geometric adjacency -> kGeometry, said in DesignModel::notes;
// - walls, columns, beams, slabs (and optionally coverings) as oriented boxes.
#pragma once

#include <string>

#include "core/bim/design_model.h"
#include "core/bim/step21_file.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcDesignReadOptions {
  // Geometric adjacency: two free ends connect when closer than
  // max(min_adjacency_tolerance_m, adjacency_radius_fraction x the larger radius):
  // real exports leave gaps (TRICAD: 9 mm between a DN50 pipe and its port).
  double min_adjacency_tolerance_m = 0.005;
  double adjacency_radius_fraction = 0.5;
  bool read_structure = true;
  bool include_coverings = false;  // IfcCovering as StructureKind::kOther
};

// Errors: kUnsupportedFormat for a schema other than IFC2X3 / IFC4 (naming
// it) or a placement kind other than IfcLocalPlacement; kInvalidData for no
// IfcProject, no pipe or duct components at all, or a malformed instance on
// the way (naming the file, #id, type and line).
Result<DesignModel> ReadIfcDesign(const Step21File& file, const IfcDesignReadOptions& options = {});

// Step21File::Read(path) then ReadIfcDesign.
Result<DesignModel> ReadIfcDesignFile(const std::string& path, const IfcDesignReadOptions& options = {});

// "IFC2X3" / "IFC4" for a file's FILE_SCHEMA, or kUnsupportedFormat.
Result<std::string> IfcSchemaOf(const Step21File& file);

}  // namespace asbuilt::bim
