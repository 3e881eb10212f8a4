// IFC GlobalIds: 128-bit identifiers written as 22 characters of IFC's own
// base-64 alphabet ("0-9A-Za-z_$", most significant bits first; the first
// character carries only 2 bits, so it is 0..3).
//
// AsBuilt derives them from a key string (e.g. "<file key>/pipe/P7"), so the
// same input always writes the same file, and a re-run of a job updates the
// same objects in a BIM tool instead of duplicating them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace asbuilt::bim {

using Guid128 = std::array<uint8_t, 16>;  // big-endian, as a UUID's bytes

// The 22-character IFC encoding of 16 bytes.
std::string EncodeIfcGuid(const Guid128& bytes);
// The inverse; nullopt unless `text` is 22 characters of the alphabet with
// the first one in 0..3.
std::optional<Guid128> DecodeIfcGuid(std::string_view text);

// A name-based UUID from `key` (128 bits of a keyed FNV-1a/splitmix mix, not
// cryptographic; RFC 4122 variant with version 8, "custom"), IFC-encoded.
std::string DeterministicIfcGuid(std::string_view key);

}  // namespace asbuilt::bim
