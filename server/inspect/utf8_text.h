// Protobuf string fields must hold valid UTF-8, but names and texts inside
// uploaded files (archive member names, EXIF camera models, IFC headers in
// Latin-1) need not be: this keeps valid UTF-8 as it is and replaces every
// byte of an invalid sequence (and control characters other than tab and
// line breaks, which multi-line WKT keeps) with '?'.
#pragma once

#include <string>
#include <string_view>

namespace asbuilt::inspect {

std::string SanitizeUtf8(std::string_view text);

}  // namespace asbuilt::inspect
