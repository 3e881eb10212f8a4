#include "server/gateway/call_metadata.h"

#include <algorithm>
#include <cctype>

#include "server/gateway/grpc_web_framing.h"

namespace asbuilt::gateway {
namespace {

std::string Lower(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower;
}

bool IsForwarded(const std::string& key) {
  if (key == "authorization") return true;
  if (key == "x-grpc-web" || key == "x-user-agent") return false;  // protocol markers of grpc-web clients
  return key.size() > 2 && key.starts_with("x-");
}

bool IsValidKey(const std::string& key) {
  return std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
  });
}

bool IsPrintable(std::string_view value) {
  return std::all_of(value.begin(), value.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte >= 0x20 && byte <= 0x7e;
  });
}

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

}  // namespace

std::optional<std::chrono::nanoseconds> ParseGrpcTimeout(std::string_view text) {
  if (text.size() < 2 || text.size() > 9) return std::nullopt;
  const std::string_view digits = text.substr(0, text.size() - 1);
  int64_t value = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  switch (text.back()) {
    case 'H': return std::chrono::hours(value);
    case 'M': return std::chrono::minutes(value);
    case 'S': return std::chrono::seconds(value);
    case 'm': return std::chrono::milliseconds(value);
    case 'u': return std::chrono::microseconds(value);
    case 'n': return std::chrono::nanoseconds(value);
    default: return std::nullopt;
  }
}

grpc::Status CallSetupFromHeaders(const HeaderList& headers, std::chrono::system_clock::time_point now,
                                  CallSetup* setup) {
  for (const auto& [name, value] : headers) {
    const std::string key = Lower(name);
    if (key == "grpc-timeout") {
      const std::optional<std::chrono::nanoseconds> timeout = ParseGrpcTimeout(value);
      if (!timeout) return Invalid("header grpc-timeout: '" + value + "' is not <digits><H|M|S|m|u|n>");
      setup->deadline = now + std::chrono::duration_cast<std::chrono::system_clock::duration>(*timeout);
      continue;
    }
    if (!IsForwarded(key)) continue;
    if (!IsValidKey(key)) return Invalid("header '" + key + "': not a valid gRPC metadata name");
    if (key.ends_with("-bin")) {
      std::string padded = value;  // grpc-web may leave the padding off
      while (padded.size() % 4 != 0) padded.push_back('=');
      Result<std::string> bytes = Base64Decode(padded);
      if (!bytes.ok()) return Invalid("header '" + key + "': " + bytes.error().message);
      setup->metadata.emplace_back(key, std::move(bytes.value()));
      continue;
    }
    if (!IsPrintable(value)) return Invalid("header '" + key + "': value has non-printable bytes");
    setup->metadata.emplace_back(key, value);
  }
  return grpc::Status::OK;
}

}  // namespace asbuilt::gateway
