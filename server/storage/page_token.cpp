#include "server/storage/page_token.h"

#include <charconv>

#include "server/storage/metadata_store.h"

namespace asbuilt::storage {
namespace {

Error BadToken(std::string_view why) {
  return MakeError(ErrorCode::kInvalidArgument, "page_token: " + std::string(why) + " (pass the token of the previous page unchanged)");
}

bool ParseInt(std::string_view text, int64_t& value) {
  if (text.empty() || text.size() > 19) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && value >= 0;
}

}  // namespace

std::string EncodeTimeIdToken(const TimeIdCursor& cursor) {
  return "t1." + std::to_string(cursor.time_us) + "." + cursor.id;
}

Result<TimeIdCursor> DecodeTimeIdToken(std::string_view token, IdKind kind) {
  if (token.substr(0, 3) != "t1.") return BadToken("not a token of this list");
  token.remove_prefix(3);
  const size_t dot = token.find('.');
  if (dot == std::string_view::npos) return BadToken("malformed");
  TimeIdCursor cursor;
  if (!ParseInt(token.substr(0, dot), cursor.time_us)) return BadToken("malformed time");
  cursor.id = std::string(token.substr(dot + 1));
  if (!ValidateId(cursor.id, kind, "page_token").ok()) return BadToken("malformed id");
  return cursor;
}

std::string EncodeSeqToken(int64_t seq) { return "s1." + std::to_string(seq); }

Result<int64_t> DecodeSeqToken(std::string_view token) {
  if (token.substr(0, 3) != "s1.") return BadToken("not a token of this list");
  int64_t seq = 0;
  if (!ParseInt(token.substr(3), seq)) return BadToken("malformed");
  return seq;
}

Status ValidatePageSize(int page_size) {
  if (page_size < 1 || page_size > kMaxPageSize) {
    return MakeError(ErrorCode::kInvalidArgument, "page_size: " + std::to_string(page_size) +
                                                      " is outside 1.." + std::to_string(kMaxPageSize));
  }
  return Status::Ok();
}

}  // namespace asbuilt::storage
