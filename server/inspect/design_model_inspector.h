// DatasetMetadata of a design model: an IFC file (ISO 10303-21) or a JSON
// document of nominal dimensions.
//
// IFC is scanned statement by statement (step_scanner.h), never loaded
// whole. From the header: the schema (FILE_SCHEMA, e.g. "IFC2X3", "IFC4",
// "IFC4X3_ADD2") and the authoring application (FILE_NAME's
// originating_system, else its preprocessor_version). From the data: every
// entity instance "#n=..." is counted, and
//   pipe segments = IfcPipeSegment + IfcFlowSegment typed (IfcRelDefinesByType)
//                   by an IfcPipeSegmentType,
//   duct segments = IfcDuctSegment + IfcFlowSegment typed by an IfcDuctSegmentType,
//   fittings      = IfcPipeFitting + IfcFlowFitting typed by an IfcPipeFittingType.
// An IfcFlowSegment with no type, or another type (cables: IfcCableSegmentType),
// is not counted: IFC2X3 exporters use IfcFlowSegment for every kind of run,
// and only its type says it is a pipe.
//
// A JSON design model must be an object; its schema is "dimensions-json".
#pragma once

#include <filesystem>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::v1 {
class DatasetMetadata;
}

namespace asbuilt::inspect {

inline constexpr uint64_t kMaxDimensionsJsonBytes = uint64_t{64} << 20;

Result<v1::DatasetMetadata> InspectDesignModel(const std::filesystem::path& file,
                                               const Progress& progress = {});

}  // namespace asbuilt::inspect
