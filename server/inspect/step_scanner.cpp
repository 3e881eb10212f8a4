#include "server/inspect/step_scanner.h"

#include <string>

#include "core/common/ascii_text.h"
#include "core/io/base/file_reader.h"

namespace asbuilt::inspect {

namespace {

constexpr size_t kChunkBytes = size_t{1} << 16;

// The statement being read: where it starts, its kept text, and whether
// the rest of it is kept too.
class StatementBuffer {
 public:
  enum class Keep { kUndecided, kAll, kHead };

  bool empty() const { return !started_; }
  uint64_t offset() const { return offset_; }

  // Appends one character of the statement (blanks before its first
  // character are dropped). False when a kept statement grows too long.
  bool Add(char c, uint64_t at, const StepCallbacks& callbacks) {
    if (!started_) {
      if (IsAsciiSpace(c)) return true;
      started_ = true;
      offset_ = at;
    }
    if (keep_ == Keep::kHead) return true;
    text_.push_back(c);
    if (keep_ == Keep::kUndecided && text_.size() >= kStepHeadBytes) Decide(callbacks);
    return text_.size() <= kMaxStepStatementBytes;
  }

  Status Finish(const StepCallbacks& callbacks) {
    if (keep_ == Keep::kUndecided) Decide(callbacks);
    StepStatement statement;
    statement.offset = offset_;
    statement.text = TrimAsciiSpace(text_);
    statement.complete = keep_ == Keep::kAll;
    Status status = callbacks.on_statement(statement);
    text_.clear();
    keep_ = Keep::kUndecided;
    started_ = false;
    return status;
  }

 private:
  void Decide(const StepCallbacks& callbacks) {
    const bool full = callbacks.want_full && callbacks.want_full(text_);
    keep_ = full ? Keep::kAll : Keep::kHead;
    if (!full && text_.size() > kStepHeadBytes) text_.resize(kStepHeadBytes);
  }

  std::string text_;
  uint64_t offset_ = 0;
  bool started_ = false;
  Keep keep_ = Keep::kUndecided;
};

}  // namespace

Status ScanStepFile(const std::filesystem::path& file, const StepCallbacks& callbacks,
                    const Progress& progress) {
  auto opened = io::FileReader::Open(file.string(), progress);
  if (!opened.ok()) return opened.error();
  io::FileReader& reader = **opened;
  StatementBuffer statement;
  bool in_string = false, in_comment = false;
  bool pending_slash = false;  // a '/' that may open "/*" (possibly across chunks)
  bool star = false;           // in a comment, the previous character was '*'
  uint64_t string_start = 0, comment_start = 0;
  bool too_long = false;
  const auto add = [&](char c, uint64_t at) {
    if (!statement.Add(c, at, callbacks)) too_long = true;
  };
  while (!reader.at_end()) {
    const uint64_t base = reader.offset();
    const size_t n = static_cast<size_t>(std::min<uint64_t>(kChunkBytes, reader.remaining()));
    const uint8_t* chunk = reader.Take(n);
    if (chunk == nullptr) {
      return reader.ErrorAt(base, reader.read_error().empty() ? "read failed" : reader.read_error(),
                            ErrorCode::kIoError);
    }
    for (size_t i = 0; i < n && !too_long; ++i) {
      const char c = static_cast<char>(chunk[i]);
      const uint64_t at = base + i;
      if (in_comment) {
        if (star && c == '/') in_comment = false;
        star = c == '*';
        continue;
      }
      if (in_string) {
        add(c, at);
        if (c == '\'') in_string = false;  // '' inside a string closes and reopens it: harmless
        continue;
      }
      if (pending_slash) {
        pending_slash = false;
        if (c == '*') {
          in_comment = true;
          star = false;
          comment_start = at - 1;
          continue;
        }
        add('/', at - 1);
      }
      if (c == '/') {
        pending_slash = true;
      } else if (c == '\'') {
        in_string = true;
        string_start = at;
        add(c, at);
      } else if (c == ';') {
        if (Status s = statement.Finish(callbacks); !s.ok()) return s;
      } else {
        add(c, at);
      }
    }
    if (too_long) return reader.ErrorAt(statement.offset(), "statement longer than 64 MiB");
    if (!reader.ReportProgress("inspect")) return MakeError(ErrorCode::kCancelled, "cancelled");
  }
  if (pending_slash) add('/', reader.size() - 1);
  if (in_string) return reader.ErrorAt(string_start, "truncated: a string is never closed");
  if (in_comment) return reader.ErrorAt(comment_start, "truncated: a comment is never closed");
  if (!statement.empty()) {
    return reader.ErrorAt(statement.offset(), "truncated: the last statement has no ';'");
  }
  return Status::Ok();
}

}  // namespace asbuilt::inspect
