#include "clients/cli/job_request.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::cli {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(JobRequest, JobTypeNamesRoundTripAndUnknownOnesListTheValidOnes) {
  EXPECT_THAT(JobTypeNames(), ElementsAre("reconstruct", "preprocess", "segment", "fit_pipes", "measure", "bim_update"));
  for (const std::string& name : JobTypeNames()) {
    v1::JobType type = v1::JOB_TYPE_UNSPECIFIED;
    ASSERT_TRUE(ParseJobType(name, &type).ok()) << name;
    EXPECT_EQ(JobTypeName(type), name);
    // Every type has its own parameter message, found by the oneof field of that name.
    ASSERT_NE(TypedParamsDescriptor(type), nullptr) << name;
  }
  EXPECT_EQ(TypedParamsDescriptor(v1::JOB_TYPE_PREPROCESS)->full_name(), "asbuilt.v1.PreprocessParams");
  EXPECT_EQ(TypedParamsDescriptor(v1::JOB_TYPE_FIT_PIPES)->full_name(), "asbuilt.v1.FitPipesParams");
  v1::JobType type;
  grpc::Status status = ParseJobType("prepro", &type);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("'prepro'"), HasSubstr("preprocess, segment")));
  EXPECT_THAT(status.error_message(), ::testing::Not(HasSubstr("unspecified")));
  EXPECT_FALSE(ParseJobType("unspecified", &type).ok());
  EXPECT_EQ(JobStateName(v1::JOB_STATE_SUCCEEDED), "succeeded");
}

TEST(JobRequest, MutableTypedParamsSelectsTheOneofCaseOfTheType) {
  v1::JobParams params;
  google::protobuf::Message* typed = MutableTypedParams(v1::JOB_TYPE_MEASURE, &params);
  ASSERT_NE(typed, nullptr);
  EXPECT_EQ(params.params_case(), v1::JobParams::kMeasure);
  EXPECT_EQ(typed, &params.measure());
  EXPECT_EQ(MutableTypedParams(v1::JOB_TYPE_UNSPECIFIED, &params), nullptr);
}

TEST(JobRequest, ParamsFileThenSetsThenSeeds) {
  testing::TempDir dir;
  testing::WriteFile(dir.File("params.json"), R"({"voxelSize": 0.05, "outliers": {"k": 12}, "removeOutliers": true})");
  testing::WriteFile(dir.File("seeds.json"),
                     R"([{"objectId": "P7", "points": [{"x": 500001.25, "y": 4000002.5, "z": 101.0}]},
                         {"role": "SEED_ROLE_GROUND", "points": [{"x": 1, "y": 2, "z": 3}]}])");
  JobParamsFlags flags;
  flags.params_file = dir.File("params.json");
  flags.sets = {"voxel_size=0.01", "params.preprocess.outliers.std_ratio=1.5", "preprocess.morton_sort=true"};
  flags.seeds_file = dir.File("seeds.json");
  flags.priority = 5;
  flags.name = "yard";
  v1::SubmitJobRequest request;
  ASSERT_TRUE(ApplyJobParamsFlags(v1::JOB_TYPE_PREPROCESS, flags, &request).ok());
  EXPECT_EQ(request.type(), v1::JOB_TYPE_PREPROCESS);
  const v1::PreprocessParams& params = request.params().preprocess();
  EXPECT_DOUBLE_EQ(params.voxel_size(), 0.01);  // --set wins over the file
  EXPECT_EQ(params.outliers().k(), 12);          // from the file
  EXPECT_DOUBLE_EQ(params.outliers().std_ratio(), 1.5);
  EXPECT_TRUE(params.remove_outliers());
  EXPECT_TRUE(params.morton_sort());
  ASSERT_EQ(request.seeds_size(), 2);
  EXPECT_EQ(request.seeds(0).object_id(), "P7");
  EXPECT_DOUBLE_EQ(request.seeds(0).points(0).x(), 500001.25);
  EXPECT_DOUBLE_EQ(request.seeds(0).points(0).y(), 4000002.5);
  EXPECT_EQ(request.seeds(1).role(), v1::SEED_ROLE_GROUND);
  EXPECT_EQ(request.priority(), 5);
  EXPECT_EQ(request.name(), "yard");
}

TEST(JobRequest, ParamsFileErrorsNameTheFile) {
  testing::TempDir dir;
  JobParamsFlags flags;
  flags.params_file = dir.File("missing.json");
  v1::SubmitJobRequest request;
  grpc::Status status = ApplyJobParamsFlags(v1::JOB_TYPE_PREPROCESS, flags, &request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("missing.json"));

  testing::WriteFile(dir.File("typo.json"), R"({"voxelSise": 0.05})");
  flags.params_file = dir.File("typo.json");
  status = ApplyJobParamsFlags(v1::JOB_TYPE_PREPROCESS, flags, &request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("typo.json"), HasSubstr("PreprocessParams"), HasSubstr("voxelSise")));

  testing::WriteFile(dir.File("truncated.json"), R"({"voxelSize": )");
  flags.params_file = dir.File("truncated.json");
  EXPECT_EQ(ApplyJobParamsFlags(v1::JOB_TYPE_PREPROCESS, flags, &request).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  flags.params_file.clear();
  flags.sets = {"preprocess.voxel=1"};
  status = ApplyJobParamsFlags(v1::JOB_TYPE_PREPROCESS, flags, &request);
  EXPECT_THAT(status.error_message(), HasSubstr("unknown field 'voxel'"));
}

TEST(SeedsJson, ParsesGroupsAndRejectsMalformedInputNamingTheSource) {
  std::vector<v1::SeedGroup> seeds;
  ASSERT_TRUE(ParseSeedsJson("[]", "s.json", &seeds).ok());
  EXPECT_TRUE(seeds.empty());
  ASSERT_TRUE(ParseSeedsJson(R"([{"object_id": "P1", "role": "SEED_ROLE_COMPONENT",
                                   "points": [{"x": 1.5, "y": -2, "z": 3e2}, {"x": 0, "y": 0, "z": 0}]}])",
                             "s.json", &seeds)
                  .ok());
  ASSERT_EQ(seeds.size(), 1u);
  EXPECT_EQ(seeds[0].object_id(), "P1");
  EXPECT_EQ(seeds[0].role(), v1::SEED_ROLE_COMPONENT);
  ASSERT_EQ(seeds[0].points_size(), 2);
  EXPECT_DOUBLE_EQ(seeds[0].points(0).z(), 300.0);

  grpc::Status status = ParseSeedsJson(R"([{"objectId": "P1", "points": [{"x": 1,)", "s.json", &seeds);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("s.json: byte"), HasSubstr("not valid JSON")));
  status = ParseSeedsJson(R"("P1")", "s.json", &seeds);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("expected a JSON array"), HasSubstr("string")));
  status = ParseSeedsJson(R"({"objectId": "P1"})", "s.json", &seeds);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("objectId"), HasSubstr("unknown key")));
  status = ParseSeedsJson(R"([{"objectId": "P1"}, {"objectid": "P2"}])", "s.json", &seeds);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("seed group 1"), HasSubstr("objectid")));
  status = ParseSeedsJson(R"([{"role": "SEED_ROLE_SKY"}])", "s.json", &seeds);
  EXPECT_THAT(status.error_message(), HasSubstr("seed group 0"));
  status = ParseSeedsJson(R"([{"points": [{"x": "east"}]}])", "s.json", &seeds);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(ParseSeedsJson("", "s.json", &seeds).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace asbuilt::cli
