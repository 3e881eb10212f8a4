// Small helpers shared by the SQLite store's source files.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::storage {

inline Error NotFoundError(std::string_view what, std::string_view id) {
  return MakeError(ErrorCode::kNotFound, std::string(what) + " " + std::string(id) + " not found");
}

// SQLite integers are signed 64-bit: larger sizes are refused, naming the field.
inline Status CheckFitsInt64(uint64_t value, std::string_view field) {
  if (value > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(field) + ": " + std::to_string(value) + " is too large");
  }
  return Status::Ok();
}

}  // namespace asbuilt::storage
