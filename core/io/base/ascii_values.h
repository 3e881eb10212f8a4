// Text <-> typed values for the ascii variants of PLY and PCD. Parsing writes
// the value's host-order bytes, so ascii records can be packed and handed to
// PointRecordDecoder like binary ones. Formatting is the shortest text that
// reads back to the same bits (std::to_chars), so ascii files round-trip exactly.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud/scalar_field.h"

namespace asbuilt::io {

// Parses `token` as a value of `type` into out (ScalarTypeSize(type) bytes).
// Integers also accept an integral decimal ("3.0"); a leading '+' is allowed.
// False when the token is not a number of that type or out of its range.
bool ParseAsciiValue(std::string_view token, ScalarType type, uint8_t* out);

// Parses an unsigned integer token (list counts, PCL's integer-written rgb).
bool ParseAsciiUnsigned(std::string_view token, uint64_t& value);

// Appends the value at `raw` (host order) as the shortest round-trip text.
void AppendAsciiValue(std::string& out, ScalarType type, const uint8_t* raw);

// Splits a line on spaces, tabs and stray '\r'.
void SplitAsciiTokens(std::string_view line, std::vector<std::string_view>& tokens);

// True when the text holds only whitespace.
bool IsBlank(std::string_view text);

}  // namespace asbuilt::io
