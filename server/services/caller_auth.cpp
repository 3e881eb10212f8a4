#include "server/services/caller_auth.h"

#include <string_view>

#include "core/common/ascii_text.h"

namespace asbuilt::services {
namespace {

constexpr std::string_view kBearer = "bearer ";

Error Unauthenticated(std::string reason) { return MakeError(ErrorCode::kUnauthenticated, std::move(reason)); }

}  // namespace

Result<Caller> CallerAuth::Authenticate(const grpc::ServerContext& context) const {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    if (require_token_) {
      return Unauthenticated(
          "this server requires an API token: send \"authorization: Bearer <token>\" (asbuilt --token or "
          "ASBUILT_TOKEN; an administrator creates one with `asbuiltd tokens add NAME`)");
    }
    return Caller{};
  }
  const std::string_view value(it->second.data(), it->second.size());
  if (value.size() <= kBearer.size() || AsciiLower(value.substr(0, kBearer.size())) != kBearer) {
    return Unauthenticated("the authorization metadata must be \"Bearer <token>\"");
  }
  const std::string_view secret = TrimAsciiSpace(value.substr(kBearer.size()));
  auto token = store_.FindApiToken(secret);
  if (!token.ok()) {
    if (token.error().code == ErrorCode::kUnauthenticated || token.error().code == ErrorCode::kInvalidArgument) {
      return Unauthenticated("unknown API token");
    }
    return token.error();
  }
  Caller caller;
  caller.owner = token->id;
  caller.quota_bytes = token->quota_bytes;
  return caller;
}

}  // namespace asbuilt::services
