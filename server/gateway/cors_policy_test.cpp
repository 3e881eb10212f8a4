#include "server/gateway/cors_policy.h"

#include <gtest/gtest.h>

#include <map>

namespace asbuilt::gateway {
namespace {

std::map<std::string, std::string> AsMap(const CorsHeaders& cors) {
  return {cors.headers.begin(), cors.headers.end()};
}

TEST(CorsPolicy, DefaultAllowsNoOtherOrigin) {
  const CorsPolicy none({});
  EXPECT_FALSE(none.Allows("https://evil.example"));
  EXPECT_TRUE(none.ForRequest("https://evil.example").headers.empty());
  EXPECT_TRUE(none.ForPreflight("https://evil.example").headers.empty());
}

TEST(CorsPolicy, ListedOriginsOnlyAndExactly) {
  const CorsPolicy listed({"https://dash.example.com", "http://localhost:5173"});
  EXPECT_TRUE(listed.Allows("https://dash.example.com"));
  EXPECT_TRUE(listed.Allows("http://localhost:5173"));
  EXPECT_FALSE(listed.Allows("https://dash.example.com.evil.example"));
  EXPECT_FALSE(listed.Allows("http://dash.example.com"));
  EXPECT_FALSE(listed.Allows(""));
  const auto headers = AsMap(listed.ForRequest("http://localhost:5173"));
  EXPECT_EQ(headers.at("Access-Control-Allow-Origin"), "http://localhost:5173");
  EXPECT_EQ(headers.at("Vary"), "Origin");
  EXPECT_NE(headers.at("Access-Control-Expose-Headers").find("grpc-status, grpc-message"), std::string::npos);
  EXPECT_EQ(headers.count("Access-Control-Allow-Credentials"), 0u);
}

TEST(CorsPolicy, StarAllowsAnyOriginAndPreflightListsGrpcWebHeaders) {
  const CorsPolicy any({"*"});
  const auto headers = AsMap(any.ForPreflight("https://anything.example"));
  EXPECT_EQ(headers.at("Access-Control-Allow-Origin"), "https://anything.example");
  const std::string allowed = headers.at("Access-Control-Allow-Headers");
  for (const char* header : {"authorization", "content-type", "x-grpc-web", "x-user-agent", "grpc-timeout"}) {
    EXPECT_NE(allowed.find(header), std::string::npos) << header;
  }
  EXPECT_NE(headers.at("Access-Control-Allow-Methods").find("PUT"), std::string::npos);
  EXPECT_EQ(headers.at("Access-Control-Max-Age"), "600");
}

}  // namespace
}  // namespace asbuilt::gateway
