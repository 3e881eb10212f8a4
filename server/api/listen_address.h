// The address the server listens on, from a --listen flag: "host:port" or
// "[ipv6]:port". Parsed strictly here (rather than left to gRPC) so a typo
// is a clear start-up error, and so the server knows whether it is reachable
// beyond loopback (then API tokens are required).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::api {

struct ListenAddress {
  std::string host;   // "127.0.0.1", "::1" (no brackets), "0.0.0.0", "localhost", "scan-srv.local"
  uint16_t port = 0;  // 0 = an ephemeral port chosen by the OS
  bool ipv6 = false;  // host is an IPv6 literal

  // 127.0.0.0/8, ::1 or "localhost": only this machine can connect.
  bool IsLoopback() const;
  // "host:port" / "[host]:port" with the given port (the chosen one after binding).
  std::string WithPort(int port_number) const;
  std::string ToString() const { return WithPort(port); }
};

// kInvalidArgument naming the flag and the reason ("missing port",
// "port 70000 out of range 0..65535", ...).
Result<ListenAddress> ParseListenAddress(std::string_view text, std::string_view flag = "--listen");

}  // namespace asbuilt::api
