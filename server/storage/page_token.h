// Keyset page tokens: a page token names the last item of the previous page,
// never an offset, so rows inserted or deleted meanwhile cannot make a client
// skip or repeat an item. Tokens are opaque to clients and validated here
// (kInvalidArgument "page_token: ...") because they come back from them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "server/storage/safe_names.h"

namespace asbuilt::storage {

struct TimeIdCursor {
  int64_t time_us = 0;
  std::string id;
};

std::string EncodeTimeIdToken(const TimeIdCursor& cursor);
Result<TimeIdCursor> DecodeTimeIdToken(std::string_view token, IdKind kind);

std::string EncodeSeqToken(int64_t seq);
Result<int64_t> DecodeSeqToken(std::string_view token);

// kInvalidArgument "page_size: ..." outside 1..kMaxPageSize.
Status ValidatePageSize(int page_size);

}  // namespace asbuilt::storage
