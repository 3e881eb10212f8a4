#include "server/api/listen_address.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <charconv>

namespace asbuilt::api {
namespace {

Error Invalid(std::string_view flag, std::string_view text, std::string_view reason) {
  std::string message(flag);
  message += " '";
  message += text;
  message += "': ";
  message += reason;
  message += " (expected HOST:PORT or [IPV6]:PORT, e.g. 127.0.0.1:50051)";
  return MakeError(ErrorCode::kInvalidArgument, std::move(message));
}

bool IsIpv4Literal(const std::string& host) {
  in_addr addr{};
  return inet_pton(AF_INET, host.c_str(), &addr) == 1;
}

bool IsIpv6Literal(const std::string& host) {
  in6_addr addr{};
  return inet_pton(AF_INET6, host.c_str(), &addr) == 1;
}

// RFC 1123 host name: dot-separated labels of letters, digits and '-', no
// label empty, longer than 63 or starting/ending with '-'.
bool IsHostName(std::string_view host) {
  if (host.empty() || host.size() > 253) return false;
  size_t start = 0;
  while (start <= host.size()) {
    const size_t dot = std::min(host.find('.', start), host.size());
    const std::string_view label = host.substr(start, dot - start);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') return false;
    const bool ok = std::all_of(label.begin(), label.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '-';
    });
    if (!ok) return false;
    start = dot + 1;
  }
  return true;
}

// A label of digits only as the last label reads as a malformed IPv4 address
// ("127.0.0.256"), never as a name.
bool LooksNumeric(std::string_view host) {
  const size_t dot = host.rfind('.');
  const std::string_view last = dot == std::string_view::npos ? host : host.substr(dot + 1);
  return !last.empty() && std::all_of(last.begin(), last.end(), [](unsigned char c) {
    return std::isdigit(c);
  });
}

}  // namespace

bool ListenAddress::IsLoopback() const {
  if (ipv6) {
    in6_addr addr{};
    return inet_pton(AF_INET6, host.c_str(), &addr) == 1 && IN6_IS_ADDR_LOOPBACK(&addr);
  }
  in_addr addr{};
  if (inet_pton(AF_INET, host.c_str(), &addr) == 1) return (ntohl(addr.s_addr) >> 24) == 127;
  std::string lower = host;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower == "localhost";
}

std::string ListenAddress::WithPort(int port_number) const {
  const std::string host_part = ipv6 ? "[" + host + "]" : host;
  return host_part + ":" + std::to_string(port_number);
}

Result<ListenAddress> ParseListenAddress(std::string_view text, std::string_view flag) {
  if (text.empty()) return Invalid(flag, text, "empty");
  if (text.starts_with("unix:")) return Invalid(flag, text, "unix sockets are not supported");
  ListenAddress address;
  std::string_view port_text;
  if (text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string_view::npos) return Invalid(flag, text, "'[' without ']'");
    address.host = std::string(text.substr(1, close - 1));
    if (!IsIpv6Literal(address.host)) return Invalid(flag, text, "not an IPv6 address inside [...]");
    address.ipv6 = true;
    if (close + 1 >= text.size() || text[close + 1] != ':') return Invalid(flag, text, "missing port");
    port_text = text.substr(close + 2);
  } else {
    const size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) return Invalid(flag, text, "missing port");
    if (text.substr(0, colon).find(':') != std::string_view::npos) {
      return Invalid(flag, text, "an IPv6 address needs brackets");
    }
    address.host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
    if (address.host.empty()) return Invalid(flag, text, "missing host");
    if (!IsIpv4Literal(address.host) && (LooksNumeric(address.host) || !IsHostName(address.host))) {
      return Invalid(flag, text, "not an IPv4 address or host name");
    }
  }
  if (port_text.empty()) return Invalid(flag, text, "missing port");
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), value);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && value > 65535)) {
    return Invalid(flag, text, "port out of range 0..65535");
  }
  if (ec != std::errc() || end != port_text.data() + port_text.size()) {
    return Invalid(flag, text, "port is not a number");
  }
  address.port = static_cast<uint16_t>(value);
  return address;
}

}  // namespace asbuilt::api
