// Writes the design IFC back with bim_update's verdicts (ifc_update.h)
// applied, through the lossless STEP-21 layer: the same schema as the input
// (an IFC2X3 file stays IFC2X3 and gains only IFC2X3 entities), every
// instance not involved copied byte for byte.
//
// Per status:
// - kCorrected: a new IfcLocalPlacement (relative to the element's original
//   parent placement, inverse-composed) at the as-built position; segments
//   also get a new body (IfcExtrudedAreaSolid of the corrected or original
//   profile along the as-built axis, the new length) and their ports new
//   placements at the new ends. The element instance is rewritten only in
//   its ObjectPlacement / Representation arguments (ports: ObjectPlacement).
// - kConfirmed / kMissing: geometry kept.
// - kExtra: a new element (IFC4 IfcPipeSegment / IfcDuctSegment /
//   IfcPipeFitting / IfcDuctFitting; IFC2X3 IfcFlowSegment / IfcFlowFitting
//   typed by an IfcPipeSegmentType etc. through a new IfcRelDefinesByType)
//   with the caller's GUID, the file's IfcOwnerHistory, in the storey of the
//   design's components (a new IfcRelContainedInSpatialStructure).
// - all: a new property set (Pset_AsBuiltUpdate: Status, Deviation,
//   MatchConfidence) through a new IfcRelDefinesByProperties; the existing
//   property sets stay as they were.
#pragma once

#include <span>
#include <string>

#include "core/bim/design_model.h"
#include "core/bim/ifc_update.h"
#include "core/bim/step21_file.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcUpdateOptions {
  std::string guid_key = "asbuilt-update";  // seeds GlobalIds of new instances (deterministic output)
  std::string application = "AsBuilt";      // named in the new property sets' description
  std::string pset_name = "Pset_AsBuiltUpdate";
};

// `design` must be what ReadIfcDesign returned for `original`. Errors:
// kInvalidArgument for an update naming no design component, two updates of
// one component, a non-finite or zero-length geometry, a kExtra without a
// section, or invalid UTF-8; kInvalidData when an IFC2X3 file has no
// IfcOwnerHistory to reuse or an element's placement is malformed;
// kUnsupportedFormat for a schema other than IFC2X3 / IFC4.
Result<std::string> WriteUpdatedIfc(const Step21File& original, const DesignModel& design,
                                    std::span<const ComponentUpdate> updates, const IfcUpdateOptions& options = {});

// The same, written to `path` atomically (temporary + fsync + rename);
// kIoError naming the path when it cannot be written.
Status WriteUpdatedIfcFile(const std::string& path, const Step21File& original, const DesignModel& design,
                           std::span<const ComponentUpdate> updates, const IfcUpdateOptions& options = {});

}  // namespace asbuilt::bim
