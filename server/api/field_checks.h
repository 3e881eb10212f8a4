// Range checks for request fields whose errors name the field path, the
// rule and the unit: "params.preprocess.voxel_size: must be >= 0 (m), got
// -0.5". The API's convention (proto/asbuilt/v1/common.proto) is that 0
// means "the default" for most numeric fields; `ZeroIs` says which.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::api {

// Lengths beyond this are absurd for any site (and lose mm in float math).
inline constexpr double kMaxLength = 10'000.0;  // m

enum class ZeroIs { kDefault, kValue };

// A closed or open interval [lo, hi], (lo, hi), ... for doubles.
struct DoubleRange {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
};

// Finite and within `range`; with ZeroIs::kDefault a 0 is always accepted.
Status CheckDouble(const std::string& path, double value, DoubleRange range, std::string_view unit,
                   ZeroIs zero = ZeroIs::kDefault);
// A length in m: finite, 0 <= value <= kMaxLength (0 = default or "off").
Status CheckLength(const std::string& path, double value);
// A length in m that must be given: finite, 0 < value <= kMaxLength.
Status CheckRequiredLength(const std::string& path, double value);
// An integer within [lo, hi]; with ZeroIs::kDefault a 0 is always accepted.
Status CheckInt(const std::string& path, int64_t value, int64_t lo, int64_t hi, std::string_view unit,
                ZeroIs zero = ZeroIs::kDefault);
// A proto3 enum value known to this build (an open enum may carry others).
Status CheckEnum(const std::string& path, int value, bool (*is_valid)(int));

// Server-chosen ids: 1..64 characters of [A-Za-z0-9_-].
Status CheckId(const std::string& path, std::string_view id);
// Artifact names: 1..128 characters of [A-Za-z0-9._-], not starting with '.'.
Status CheckArtifactName(const std::string& path, std::string_view name);
// Free text from a client: at most `max_bytes`, no control characters
// (C0 or DEL), optionally non-empty.
Status CheckText(const std::string& path, std::string_view text, size_t max_bytes, bool required);

}  // namespace asbuilt::api

// Returns the Status of `expr` from the enclosing function when it failed:
// ASBUILT_RETURN_IF_ERROR(CheckLength(path, value));
#define ASBUILT_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::asbuilt::Status asbuilt_status_ = (expr);        \
    if (!asbuilt_status_.ok()) return asbuilt_status_; \
  } while (false)
