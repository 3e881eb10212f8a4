// Who is calling: the bearer API token a call carries ("authorization:
// Bearer <secret>" metadata; the HTTP gateway forwards the header as is).
// Only the token's SHA-256 is stored, so a stolen database reveals no secret.
//
// When tokens are required (the server listens beyond loopback) a call
// without a valid one is UNAUTHENTICATED. Otherwise a call without a token
// acts as the local user (owner ""); one with a token must still present a
// valid one, so a typo is an error rather than silently someone else.
// Every record is owned, and a caller only sees its own: another owner's
// dataset or job is NOT_FOUND, not PERMISSION_DENIED, so ids cannot be probed.
#pragma once

#include <grpcpp/server_context.h>

#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::services {

struct Caller {
  std::string owner;        // the token id (tok_...), "" for the local user
  uint64_t quota_bytes = 0; // the token's quota, 0 = unlimited
  bool has_token() const { return !owner.empty(); }
};

class CallerAuth {
 public:
  CallerAuth(storage::MetadataStore& store, bool require_token) : store_(store), require_token_(require_token) {}
  Result<Caller> Authenticate(const grpc::ServerContext& context) const;
  bool require_token() const { return require_token_; }

 private:
  storage::MetadataStore& store_;
  bool require_token_;
};

}  // namespace asbuilt::services
