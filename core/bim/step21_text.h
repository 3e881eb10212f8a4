// ISO 10303-21 lexical pieces for writing IFC by hand: string literals with
// the standard's escapes and reals that read back to the same double.
#pragma once

#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::bim {

// A quoted STEP string from UTF-8: ' doubled, \ doubled, printable ASCII
// as is, everything else as \X2\hhhh\X0\ (UTF-16, surrogate pairs for
// characters beyond U+FFFF, as IFC4 implementations read them).
// kInvalidArgument when `utf8` is not valid UTF-8.
Result<std::string> EncodeStepString(std::string_view utf8);

// The shortest text that reads back to exactly `value`, in STEP's real
// syntax: always a '.', exponent as "E" ("1.", "0.25", "5.E-05",
// "500000.1234567"). `value` must be finite.
std::string FormatStepReal(double value);

}  // namespace asbuilt::bim
