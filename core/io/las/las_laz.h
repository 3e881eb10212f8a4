// LAZ detection: LASzip marks a compressed file by setting bit 7 (and, in
// older versions, bit 6) of the point format byte and by a VLR of user
// "laszip encoded", record 22204.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::io::las {

inline constexpr std::string_view kLaszipUserId = "laszip encoded";
inline constexpr uint16_t kLaszipRecordId = 22204;

bool IsLazPointFormatByte(uint8_t point_format_byte);
bool IsLaszipVlr(std::string_view user_id, uint16_t record_id);

// The kUnsupportedFormat error for a LAZ file, with how to decompress it.
Error LazError(const std::string& path);

}  // namespace asbuilt::io::las
