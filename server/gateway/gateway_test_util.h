// Test helpers of the gateway tests: hand-written grpc-web framing (so the
// tests do not check the gateway's framing code against itself), a raw
// HTTP/1.1 exchange over a socket (for request targets an HTTP client
// would normalise, like "/../etc/passwd"), and a real gRPC server with the
// real HealthService behind an in-process channel.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "server/api/health_service.h"
#include "server/gateway/gateway.h"

namespace asbuilt::gateway::testing {

struct HandFrame {
  uint8_t flags = 0;
  std::string payload;
};

// flag byte, 4-byte big-endian length, payload.
inline std::string HandFrameBytes(uint8_t flags, const std::string& payload) {
  const auto n = static_cast<uint32_t>(payload.size());
  std::string out;
  out.push_back(static_cast<char>(flags));
  out.push_back(static_cast<char>(n >> 24));
  out.push_back(static_cast<char>((n >> 16) & 0xff));
  out.push_back(static_cast<char>((n >> 8) & 0xff));
  out.push_back(static_cast<char>(n & 0xff));
  return out + payload;
}

// Splits a response body into frames; fails the test on a truncated one.
inline std::vector<HandFrame> HandParseFrames(const std::string& body) {
  std::vector<HandFrame> frames;
  size_t at = 0;
  while (at < body.size()) {
    EXPECT_GE(body.size() - at, 5u) << "truncated frame header at " << at;
    if (body.size() - at < 5) break;
    const auto b = [&](size_t i) { return static_cast<uint32_t>(static_cast<unsigned char>(body[at + i])); };
    const uint32_t n = (b(1) << 24) | (b(2) << 16) | (b(3) << 8) | b(4);
    EXPECT_GE(body.size() - at - 5, n) << "truncated frame at " << at;
    if (body.size() - at - 5 < n) break;
    frames.push_back({static_cast<uint8_t>(b(0)), body.substr(at + 5, n)});
    at += 5 + n;
  }
  return frames;
}

// One HTTP/1.1 request written as given, the whole response read back
// (the request asks the server to close the connection).
inline std::string RawHttpExchange(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  std::string response;
  char buffer[4096];
  while (true) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    response.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return response;
}

inline std::string RawGet(int port, const std::string& target) {
  return RawHttpExchange(port, "GET " + target + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
}

// The status code of a raw response ("HTTP/1.1 404 Not Found" -> 404).
inline int RawStatus(const std::string& response) {
  if (response.size() < 12 || response.compare(0, 5, "HTTP/") != 0) return -1;
  return std::stoi(response.substr(9, 3));
}

// A gRPC server with the real HealthService and nothing else, reached over
// its in-process channel, exactly as asbuiltd hands the gateway its own.
class HealthServer {
 public:
  HealthServer() : health_("9.9.9", [] { return api::QueueCounts{2, 1}; }) {
    grpc::ServerBuilder builder;
    builder.RegisterService(&health_);
    server_ = builder.BuildAndStart();
    channel_ = server_->InProcessChannel(grpc::ChannelArguments());
  }
  ~HealthServer() { server_->Shutdown(); }

  api::HealthService& health() { return health_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  GatewayOptions Options() const {
    GatewayOptions options;
    options.port = 0;
    options.channel = channel_;
    options.threads = 4;
    return options;
  }

 private:
  api::HealthService health_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace asbuilt::gateway::testing
