#include "clients/cli/exit_codes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::cli {
namespace {

int Code(grpc::StatusCode code) { return ToInt(ExitCodeForStatus(code)); }

TEST(ExitCodes, EveryStatusCodeMapsToTheDocumentedExitStatus) {
  EXPECT_EQ(Code(grpc::StatusCode::OK), 0);
  EXPECT_EQ(Code(grpc::StatusCode::NOT_FOUND), 3);
  EXPECT_EQ(Code(grpc::StatusCode::INVALID_ARGUMENT), 4);
  EXPECT_EQ(Code(grpc::StatusCode::FAILED_PRECONDITION), 4);
  EXPECT_EQ(Code(grpc::StatusCode::OUT_OF_RANGE), 4);
  EXPECT_EQ(Code(grpc::StatusCode::ALREADY_EXISTS), 4);
  EXPECT_EQ(Code(grpc::StatusCode::UNAUTHENTICATED), 5);
  EXPECT_EQ(Code(grpc::StatusCode::PERMISSION_DENIED), 5);
  EXPECT_EQ(Code(grpc::StatusCode::UNAVAILABLE), 6);
  EXPECT_EQ(Code(grpc::StatusCode::DEADLINE_EXCEEDED), 6);
  EXPECT_EQ(Code(grpc::StatusCode::RESOURCE_EXHAUSTED), 7);
  EXPECT_EQ(Code(grpc::StatusCode::DATA_LOSS), 8);
  for (grpc::StatusCode code : {grpc::StatusCode::CANCELLED, grpc::StatusCode::UNKNOWN, grpc::StatusCode::ABORTED,
                                grpc::StatusCode::UNIMPLEMENTED, grpc::StatusCode::INTERNAL}) {
    EXPECT_EQ(Code(code), 1) << StatusCodeName(code);
  }
  // 2 (usage) comes only from the command-line parser, never from a status.
  for (int code = 0; code <= 16; ++code) EXPECT_NE(Code(static_cast<grpc::StatusCode>(code)), 2);
}

TEST(ExitCodes, JobOutcomes) {
  EXPECT_EQ(ToInt(ExitCodeForJobState(v1::JOB_STATE_SUCCEEDED)), 0);
  EXPECT_EQ(ToInt(ExitCodeForJobState(v1::JOB_STATE_FAILED)), 1);
  EXPECT_EQ(ToInt(ExitCodeForJobState(v1::JOB_STATE_CANCELLED)), 1);
}

TEST(ExitCodes, NamesAndHelpText) {
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::NOT_FOUND), "NOT_FOUND");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::DATA_LOSS), "DATA_LOSS");
  EXPECT_EQ(StatusCodeName(static_cast<grpc::StatusCode>(99)), "UNKNOWN");
  const std::string help(ExitCodesHelp());
  for (int code = 0; code <= 8; ++code) EXPECT_THAT(help, ::testing::HasSubstr(std::to_string(code) + "  ")) << code;
}

}  // namespace
}  // namespace asbuilt::cli
