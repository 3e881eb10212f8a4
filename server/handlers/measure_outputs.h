// The artifacts of a measure job: report.json (measure_report.h),
// wireframe.step (the edges and corners as one named wireframe, global
// coordinates), segments.ply (the component's points coloured by plane,
// label = plane id, -1 for clutter), dimensions.svg and dimensions.png (the
// three-view drawing, core/measurement/dimension_drawing.h) and
// component.ifc (an IfcBeam of the face polygons, core/measurement/
// face_polygons.h and core/bim/ifc4_component_writer.h).
#pragma once

#include <optional>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/measurement/component_measurement.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/measure_report.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

Status WriteMeasureOutputs(jobs::JobContext& context, const ComponentMeasurement& m, const ResolvedInput& input,
                           const std::optional<MeasureDesign>& design, const Progress& progress);

}  // namespace asbuilt::handlers
