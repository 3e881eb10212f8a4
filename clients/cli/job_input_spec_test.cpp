#include "clients/cli/job_input_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::cli {
namespace {

using ::testing::HasSubstr;

TEST(JobInputSpec, DatasetIdsAndArtifactRefs) {
  v1::JobInput input;
  ASSERT_TRUE(ParseJobInput("ds_abc", &input).ok());
  EXPECT_EQ(input.dataset_id(), "ds_abc");
  EXPECT_EQ(FormatJobInput(input), "ds_abc");
  ASSERT_TRUE(ParseJobInput("job_12:dense.ply", &input).ok());
  ASSERT_TRUE(input.has_artifact());
  EXPECT_EQ(input.artifact().job_id(), "job_12");
  EXPECT_EQ(input.artifact().artifact_name(), "dense.ply");
  EXPECT_EQ(FormatJobInput(input), "job_12:dense.ply");
}

TEST(JobInputSpec, MalformedInputsSayWhatIsExpected) {
  v1::JobInput input;
  for (const char* bad : {"", "cloud.ply", "ds_", "ds_a:b", "job_12", "job_12:", "job_:x.ply", "DS_abc"}) {
    grpc::Status status = ParseJobInput(bad, &input);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad;
    EXPECT_THAT(status.error_message(), HasSubstr("JOB_ID:ARTIFACT")) << bad;
  }
}

}  // namespace
}  // namespace asbuilt::cli
