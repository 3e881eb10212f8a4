#include "server/api/listen_address.h"

#include <gtest/gtest.h>

namespace asbuilt::api {
namespace {

ListenAddress ParseOk(std::string_view text) {
  Result<ListenAddress> parsed = ParseListenAddress(text);
  EXPECT_TRUE(parsed.ok()) << text << ": " << (parsed.ok() ? "" : parsed.error().message);
  return parsed.ok() ? *parsed : ListenAddress{};
}

TEST(ListenAddress, ParsesIpv4Ipv6AndNames) {
  const ListenAddress v4 = ParseOk("127.0.0.1:50051");
  EXPECT_EQ(v4.host, "127.0.0.1");
  EXPECT_EQ(v4.port, 50051);
  EXPECT_FALSE(v4.ipv6);

  const ListenAddress ephemeral = ParseOk("127.0.0.1:0");
  EXPECT_EQ(ephemeral.port, 0);

  const ListenAddress v6 = ParseOk("[::1]:8080");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.port, 8080);
  EXPECT_TRUE(v6.ipv6);

  const ListenAddress name = ParseOk("scan-server.site.local:65535");
  EXPECT_EQ(name.host, "scan-server.site.local");
  EXPECT_EQ(name.port, 65535);
}

TEST(ListenAddress, KnowsWhatIsLoopback) {
  EXPECT_TRUE(ParseOk("127.0.0.1:1").IsLoopback());
  EXPECT_TRUE(ParseOk("127.255.0.9:1").IsLoopback());
  EXPECT_TRUE(ParseOk("[::1]:1").IsLoopback());
  EXPECT_TRUE(ParseOk("LocalHost:1").IsLoopback());
  EXPECT_FALSE(ParseOk("0.0.0.0:1").IsLoopback());
  EXPECT_FALSE(ParseOk("[::]:1").IsLoopback());
  EXPECT_FALSE(ParseOk("192.168.1.20:1").IsLoopback());
  EXPECT_FALSE(ParseOk("128.0.0.1:1").IsLoopback());
  EXPECT_FALSE(ParseOk("example.com:1").IsLoopback());
}

TEST(ListenAddress, FormatsWithTheChosenPort) {
  EXPECT_EQ(ParseOk("127.0.0.1:0").WithPort(43123), "127.0.0.1:43123");
  EXPECT_EQ(ParseOk("[::1]:0").WithPort(7), "[::1]:7");
  EXPECT_EQ(ParseOk("localhost:5").ToString(), "localhost:5");
}

TEST(ListenAddress, RefusesMalformedAddressesNamingFlagAndReason) {
  const struct {
    const char* text;
    const char* reason;
  } cases[] = {
      {"", "empty"},
      {"127.0.0.1", "missing port"},
      {"127.0.0.1:", "missing port"},
      {":50051", "missing host"},
      {"127.0.0.1:65536", "out of range"},
      {"127.0.0.1:99999999999999999999", "out of range"},
      {"127.0.0.1:-1", "not a number"},
      {"127.0.0.1:80x", "not a number"},
      {"127.0.0.1: 80", "not a number"},
      {"127.0.0.256:80", "not an IPv4 address"},
      {"bad_host:80", "not an IPv4 address or host name"},
      {"-host:80", "not an IPv4 address or host name"},
      {"a..b:80", "not an IPv4 address or host name"},
      {"::1:80", "needs brackets"},
      {"[::1:80", "without ']'"},
      {"[::1]80", "missing port"},
      {"[127.0.0.1]:80", "not an IPv6 address"},
      {"unix:/tmp/asbuilt.sock", "unix sockets"},
      {"nonsense", "missing port"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Result<ListenAddress> parsed = ParseListenAddress(c.text, "--listen");
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(parsed.error().message.find("--listen '"), std::string::npos) << parsed.error().message;
    EXPECT_NE(parsed.error().message.find(c.reason), std::string::npos) << parsed.error().message;
  }
}

}  // namespace
}  // namespace asbuilt::api
