// Writes a StepModel to a STEP file (ISO 10303-21, AP214 "automotive design",
// the protocol every CAD package imports; AP242 would add PMI we do not
// produce). Each cylinder becomes a B-rep solid and each wireframe a compound
// of edges and vertices, each a named product (XCAF names survive the round
// trip). The file's length unit is the metre and coordinates are written as
// given: OCCT prints 13 significant digits, i.e. 1 micrometre at
// y = 4 000 000 m.
//
// OCCT's STEP parameters are process-wide; writes (and ReadStep) are
// serialised by one lock inside the module, so concurrent jobs are safe.
#pragma once

#include <string>

#include "core/cad/step_model.h"
#include "core/common/error.h"

namespace asbuilt::cad {

// Errors: kInvalidArgument for an empty model, a non-finite or non-positive
// radius/length, a zero or non-finite direction, a wireframe with nothing in
// it or a zero-length segment (each naming the item); kIoError naming `path`
// when the file cannot be written. The file appears atomically (written
// beside it, then renamed), so a failed write leaves no partial file.
Status WriteStep(const std::string& path, const StepModel& model);

// Checks a model without writing it (the same errors as WriteStep).
Status ValidateStepModel(const StepModel& model);

}  // namespace asbuilt::cad
