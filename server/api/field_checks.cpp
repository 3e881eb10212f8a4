#include "server/api/field_checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace asbuilt::api {
namespace {

Error Invalid(const std::string& path, const std::string& rule) {
  return MakeError(ErrorCode::kInvalidArgument, path + ": " + rule);
}

// "(m)", "(m; 0 = default)".
std::string UnitNote(std::string_view unit, ZeroIs zero) {
  std::string note;
  if (!unit.empty()) note += unit;
  if (zero == ZeroIs::kDefault) note += note.empty() ? "0 = default" : "; 0 = default";
  return note.empty() ? std::string() : " (" + note + ")";
}

bool IsIdChar(unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; }

}  // namespace

Status CheckDouble(const std::string& path, double value, DoubleRange range, std::string_view unit,
                   ZeroIs zero) {
  const std::string note = UnitNote(unit, zero);
  if (!std::isfinite(value)) return Invalid(path, "must be a finite number" + note);
  if (zero == ZeroIs::kDefault && value == 0.0) return Status::Ok();
  const bool low = range.lo_open ? !(value > range.lo) : !(value >= range.lo);
  if (low) {
    return Invalid(path, fmt::format("must be {} {:g}{}, got {:g}", range.lo_open ? ">" : ">=",
                                     range.lo, note, value));
  }
  const bool high = range.hi_open ? !(value < range.hi) : !(value <= range.hi);
  if (high) {
    return Invalid(path, fmt::format("must be {} {:g}{}, got {:g}", range.hi_open ? "<" : "<=",
                                     range.hi, note, value));
  }
  return Status::Ok();
}

Status CheckLength(const std::string& path, double value) {
  return CheckDouble(path, value, {0.0, kMaxLength}, "m", ZeroIs::kValue);
}

Status CheckRequiredLength(const std::string& path, double value) {
  if (value == 0.0) return Invalid(path, "required (> 0 m)");
  return CheckDouble(path, value, {0.0, kMaxLength, true}, "m", ZeroIs::kValue);
}

Status CheckInt(const std::string& path, int64_t value, int64_t lo, int64_t hi, std::string_view unit,
                ZeroIs zero) {
  if (zero == ZeroIs::kDefault && value == 0) return Status::Ok();
  if (value < lo || value > hi) {
    return Invalid(path, fmt::format("must be in {}..{}{}, got {}", lo, hi, UnitNote(unit, zero), value));
  }
  return Status::Ok();
}

Status CheckEnum(const std::string& path, int value, bool (*is_valid)(int)) {
  if (!is_valid(value)) return Invalid(path, fmt::format("unknown value {}", value));
  return Status::Ok();
}

Status CheckId(const std::string& path, std::string_view id) {
  if (id.empty()) return Invalid(path, "required (an id)");
  if (id.size() > 64) return Invalid(path, fmt::format("an id has at most 64 characters, got {}", id.size()));
  if (!std::all_of(id.begin(), id.end(), [](unsigned char c) { return IsIdChar(c); })) {
    return Invalid(path, "an id has only letters, digits, '_' and '-'");
  }
  return Status::Ok();
}

Status CheckArtifactName(const std::string& path, std::string_view name) {
  if (name.empty()) return Invalid(path, "required (an artifact name such as \"dense.ply\")");
  if (name.size() > 128) {
    return Invalid(path, fmt::format("an artifact name has at most 128 characters, got {}", name.size()));
  }
  const bool chars_ok = std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return IsIdChar(c) || c == '.';
  });
  if (!chars_ok || name.front() == '.') {
    return Invalid(path, "an artifact name has only letters, digits, '.', '_' and '-' and does not start with '.'");
  }
  return Status::Ok();
}

Status CheckText(const std::string& path, std::string_view text, size_t max_bytes, bool required) {
  if (required && text.empty()) return Invalid(path, "required");
  if (text.size() > max_bytes) {
    return Invalid(path, fmt::format("at most {} bytes, got {}", max_bytes, text.size()));
  }
  const bool control = std::any_of(text.begin(), text.end(), [](unsigned char c) {
    return c < 0x20 || c == 0x7f;
  });
  if (control) return Invalid(path, "contains a control character");
  return Status::Ok();
}

}  // namespace asbuilt::api
