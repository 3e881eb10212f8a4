// Process-wide OpenCASCADE state for STEP exchange, kept in one place:
// OCCT's STEP parameters (Interface_Static) are global and its default
// message printers write banners to stdout. Internal to core/cad (includes no
// OCCT header, but is meaningful only to the module's .cpp files).
#pragma once

#include <mutex>

namespace asbuilt::cad::internal {

// Held around every STEP read or write: the unit parameters are global, so
// two jobs must not interleave setting them and transferring.
std::mutex& StepExchangeMutex();

// Removes OCCT's stdout printers once (idempotent, thread-safe); STEP
// transfer statistics would otherwise be printed by every write.
void SilenceOcctMessages();

// Puts OCCT 7.6.3's process-wide STEP unit factors (StepData_GlobalFactors)
// back to their values in a fresh process. A transfer starts from whatever
// the previous transfer left there: a millimetre file read right after a
// write came back unconverted (1000x too small in metres). Call with the
// exchange mutex held, before reading.
void ResetStepUnitFactors();

}  // namespace asbuilt::cad::internal
