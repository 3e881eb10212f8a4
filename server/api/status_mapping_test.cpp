#include "server/api/status_mapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <string>

namespace asbuilt::api {
namespace {

constexpr ErrorCode kAllCodes[] = {
    ErrorCode::kInvalidArgument, ErrorCode::kAlreadyExists,   ErrorCode::kFailedPrecondition,
    ErrorCode::kResourceExhausted, ErrorCode::kUnauthenticated, ErrorCode::kPermissionDenied,
    ErrorCode::kInvalidData,     ErrorCode::kUnsupportedFormat, ErrorCode::kNotFound,
    ErrorCode::kIoError,         ErrorCode::kDegenerate,       ErrorCode::kCancelled,
    ErrorCode::kInternal,
};

struct Expected {
  ErrorCode code;
  grpc::StatusCode grpc;
  int http;
};

TEST(StatusMapping, EveryErrorCodeHasItsGrpcAndHttpStatus) {
  const Expected table[] = {
      {ErrorCode::kInvalidArgument, grpc::StatusCode::INVALID_ARGUMENT, 400},
      {ErrorCode::kAlreadyExists, grpc::StatusCode::ALREADY_EXISTS, 409},
      {ErrorCode::kFailedPrecondition, grpc::StatusCode::FAILED_PRECONDITION, 400},
      {ErrorCode::kResourceExhausted, grpc::StatusCode::RESOURCE_EXHAUSTED, 429},
      {ErrorCode::kUnauthenticated, grpc::StatusCode::UNAUTHENTICATED, 401},
      {ErrorCode::kPermissionDenied, grpc::StatusCode::PERMISSION_DENIED, 403},
      {ErrorCode::kInvalidData, grpc::StatusCode::INVALID_ARGUMENT, 400},
      {ErrorCode::kUnsupportedFormat, grpc::StatusCode::INVALID_ARGUMENT, 400},
      {ErrorCode::kNotFound, grpc::StatusCode::NOT_FOUND, 404},
      {ErrorCode::kIoError, grpc::StatusCode::UNAVAILABLE, 503},
      {ErrorCode::kDegenerate, grpc::StatusCode::FAILED_PRECONDITION, 400},
      {ErrorCode::kCancelled, grpc::StatusCode::CANCELLED, 499},
      {ErrorCode::kInternal, grpc::StatusCode::INTERNAL, 500},
  };
  ASSERT_EQ(std::size(table), std::size(kAllCodes));
  for (const Expected& row : table) {
    SCOPED_TRACE(std::string(ErrorCodeName(row.code)));
    EXPECT_EQ(ToGrpcCode(row.code), row.grpc);
    EXPECT_EQ(HttpStatusFor(row.code), row.http);
  }
}

TEST(StatusMapping, GrpcStatusKeepsTheReasonUnchanged) {
  const Error error = MakeError(ErrorCode::kNotFound, "dataset ds_0123: not found");
  const grpc::Status status = ToGrpcStatus(error);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(status.error_message(), "dataset ds_0123: not found");

  EXPECT_TRUE(ToGrpcStatus(Status::Ok()).ok());
  const grpc::Status failed = ToGrpcStatus(Status(MakeError(ErrorCode::kResourceExhausted, "quota")));
  EXPECT_EQ(failed.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(failed.error_message(), "quota");
}

TEST(StatusMapping, HttpFollowsGooglesMappingForEveryGrpcCode) {
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::OK), 200);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::UNKNOWN), 500);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::DEADLINE_EXCEEDED), 504);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::ABORTED), 409);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::OUT_OF_RANGE), 400);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::UNIMPLEMENTED), 501);
  EXPECT_EQ(HttpStatusFromGrpc(grpc::StatusCode::DATA_LOSS), 500);
  // A code this build does not know is a server error, not a success.
  EXPECT_EQ(HttpStatusFromGrpc(static_cast<grpc::StatusCode>(77)), 500);
}

// The proto enum mirrors the core's codes one to one, by name.
TEST(StatusMapping, ProtoErrorCodeMatchesTheCoreNameOfEveryCode) {
  std::set<int> seen;
  for (ErrorCode code : kAllCodes) {
    const v1::ErrorCode proto = ToProtoErrorCode(code);
    std::string expected = "ERROR_CODE_" + std::string(ErrorCodeName(code));
    std::transform(expected.begin(), expected.end(), expected.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    EXPECT_EQ(v1::ErrorCode_Name(proto), expected);
    EXPECT_TRUE(seen.insert(proto).second) << "two core codes share " << v1::ErrorCode_Name(proto);
  }
  // Every proto value but UNSPECIFIED is reachable.
  EXPECT_EQ(static_cast<int>(seen.size()), v1::ErrorCode_MAX);
}

TEST(StatusMapping, FillErrorInfoCarriesCodeReasonAndStage) {
  v1::ErrorInfo info;
  FillErrorInfo(MakeError(ErrorCode::kDegenerate, "picks are collinear"), "axis", &info);
  EXPECT_EQ(info.code(), v1::ERROR_CODE_DEGENERATE);
  EXPECT_EQ(info.reason(), "picks are collinear");
  EXPECT_EQ(info.stage(), "axis");
}

}  // namespace
}  // namespace asbuilt::api
