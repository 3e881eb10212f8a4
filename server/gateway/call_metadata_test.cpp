#include "server/gateway/call_metadata.h"

#include <gtest/gtest.h>

namespace asbuilt::gateway {
namespace {

TEST(CallMetadata, GrpcTimeoutUnits) {
  EXPECT_EQ(ParseGrpcTimeout("2H"), std::chrono::hours(2));
  EXPECT_EQ(ParseGrpcTimeout("3M"), std::chrono::minutes(3));
  EXPECT_EQ(ParseGrpcTimeout("10S"), std::chrono::seconds(10));
  EXPECT_EQ(ParseGrpcTimeout("1500m"), std::chrono::milliseconds(1500));
  EXPECT_EQ(ParseGrpcTimeout("7u"), std::chrono::microseconds(7));
  EXPECT_EQ(ParseGrpcTimeout("99999999n"), std::chrono::nanoseconds(99999999));
  for (const char* bad : {"", "S", "10", "10s", "-1S", "1.5S", "123456789S", "10 S"}) {
    EXPECT_FALSE(ParseGrpcTimeout(bad).has_value()) << bad;
  }
}

TEST(CallMetadata, ForwardsAuthorizationAndCustomHeadersOnly) {
  CallSetup setup;
  const auto now = std::chrono::system_clock::time_point(std::chrono::seconds(1000));
  const HeaderList headers = {{"Authorization", "Bearer s3cret"}, {"X-Request-Id", "r-1"},
                              {"X-Grpc-Web", "1"},               {"X-User-Agent", "grpc-web-javascript/0.1"},
                              {"Content-Type", "application/grpc-web"}, {"Cookie", "a=b"},
                              {"grpc-timeout", "250m"},           {"x-trace-bin", "AQID"}};
  ASSERT_TRUE(CallSetupFromHeaders(headers, now, &setup).ok());
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"authorization", "Bearer s3cret"}, {"x-request-id", "r-1"}, {"x-trace-bin", std::string("\x01\x02\x03")}};
  EXPECT_EQ(setup.metadata, expected);
  ASSERT_TRUE(setup.deadline.has_value());
  EXPECT_EQ(*setup.deadline - now, std::chrono::milliseconds(250));
}

TEST(CallMetadata, UnpaddedBinaryValuesDecode) {
  CallSetup setup;
  ASSERT_TRUE(CallSetupFromHeaders({{"x-a-bin", "AQI"}}, std::chrono::system_clock::now(), &setup).ok());
  ASSERT_EQ(setup.metadata.size(), 1u);
  EXPECT_EQ(setup.metadata[0].second, std::string("\x01\x02"));
}

TEST(CallMetadata, InvalidValuesAreInvalidArgumentNamingTheHeader) {
  for (const auto& [header, expected] : std::vector<std::pair<std::pair<std::string, std::string>, std::string>>{
           {{"x-note", std::string("tab\there")}, "header 'x-note': value has non-printable bytes"},
           {{"x-data-bin", "!!!!"}, "header 'x-data-bin': base64"},
           {{"x-na me", "v"}, "header 'x-na me': not a valid gRPC metadata name"},
           {{"grpc-timeout", "soon"}, "header grpc-timeout: 'soon'"}}) {
    CallSetup setup;
    const grpc::Status status = CallSetupFromHeaders({header}, std::chrono::system_clock::now(), &setup);
    ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << expected;
    EXPECT_NE(status.error_message().find(expected), std::string::npos) << status.error_message();
  }
}

}  // namespace
}  // namespace asbuilt::gateway
