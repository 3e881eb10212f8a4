// A streaming reader of ISO 10303-21 (STEP physical file) statements, as
// IFC files use: splits the file at ';' outside strings and comments, one
// statement at a time, so a 100 MB model never sits in memory. Only the
// first kStepHeadBytes of a statement are kept unless the caller asks for
// the whole text (header entries, relationships it must resolve).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string_view>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::inspect {

inline constexpr size_t kStepHeadBytes = 256;
inline constexpr size_t kMaxStepStatementBytes = size_t{64} << 20;

struct StepStatement {
  uint64_t offset = 0;    // byte of its first non-blank character
  std::string_view text;  // comments removed, leading blanks removed, no ';'
  bool complete = false;  // the whole statement, not just its head
};

struct StepCallbacks {
  // Asked once per statement when its head is known (kStepHeadBytes or the
  // whole statement, if shorter): true keeps all of its text.
  std::function<bool(std::string_view head)> want_full;
  // Each statement in file order; a non-ok Status stops the scan with it.
  std::function<Status(const StepStatement&)> on_statement;
};

// kInvalidData "<file>: byte <n>: ..." for an unterminated string or
// comment, or a last statement without ';' (a truncated file); kCancelled
// when `progress` asks; kNotFound / kIoError from opening.
Status ScanStepFile(const std::filesystem::path& file, const StepCallbacks& callbacks,
                    const Progress& progress = {});

}  // namespace asbuilt::inspect
