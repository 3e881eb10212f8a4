// ISO 10303-21 parameter values, parsed on demand from an instance's
// argument text: $ (unset), * (derived), integers, reals, strings (decoded
// to UTF-8), .ENUM., #refs, (lists), typed values IFCLABEL('x') and "binary".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::bim {

struct StepValue {
  enum class Kind : uint8_t { kNull, kDerived, kInteger, kReal, kString, kEnum, kRef, kList, kTyped, kBinary };
  Kind kind = Kind::kNull;
  int64_t integer = 0;     // kInteger, kRef (the id)
  double real = 0.0;       // kReal (also set for kInteger)
  std::string text;        // kString (UTF-8), kEnum (name without dots), kTyped (type, upper case), kBinary (hex digits)
  std::vector<StepValue> items;  // kList items; kTyped: its one argument

  bool IsNull() const { return kind == Kind::kNull || kind == Kind::kDerived; }
  bool IsNumber() const { return kind == Kind::kInteger || kind == Kind::kReal; }
  // A number, also inside a typed value (IFCLENGTHMEASURE(0.5)).
  std::optional<double> Number() const;
  // A string or enum, also inside a typed value.
  std::optional<std::string> Text() const;
  std::optional<int64_t> Ref() const { return kind == Kind::kRef ? std::optional<int64_t>(integer) : std::nullopt; }
};

// Parses the comma-separated arguments inside an instance's outer
// parentheses. kInvalidData naming the byte offset within `args` (plus
// `base_offset`, for messages that point into the file).
Result<std::vector<StepValue>> ParseStepArguments(std::string_view args, size_t base_offset = 0);

// The raw text of each top-level argument (spaces kept), so a writer can
// replace some arguments of an instance and copy the others exactly. Expects
// argument text that ParseStepArguments accepts.
std::vector<std::string_view> SplitStepArguments(std::string_view args);

// The UTF-8 text of a STEP string literal's contents (without the quotes):
// '' and \\ unescaped; \X\hh (ISO 8859-1), \X2\...\X0\ (UTF-16),
// \X4\...\X0\ (UTF-32), \S\c (8859 upper half) decoded; \P.\ code page
// switches skipped. kInvalidData for a malformed escape.
Result<std::string> DecodeStepString(std::string_view body);

}  // namespace asbuilt::bim
