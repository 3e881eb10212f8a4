#include "server/gateway/json_transcoding.h"

#include <gtest/gtest.h>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::gateway {
namespace {

const RestRoute& Route(const char* method, const char* path) {
  const RouteLookup lookup = FindRestRoute(method, path);
  EXPECT_NE(lookup.route, nullptr) << method << " " << path;
  return *lookup.route;
}

TEST(JsonTranscoding, QueryParametersSetFieldsByCamelOrProtoName) {
  const RestRoute& list = Route("GET", "/v1/datasets");
  v1::ListDatasetsRequest request;
  const QueryParams query = {{"pageSize", "25"}, {"page_token", "tok"}, {"kind", "DATASET_KIND_IMAGE_SET"},
                             {"namePrefix", "site A/"}};
  ASSERT_TRUE(BuildRestRequest(list, {}, query, "", &request).ok());
  EXPECT_EQ(request.page_size(), 25);
  EXPECT_EQ(request.page_token(), "tok");
  EXPECT_EQ(request.kind(), v1::DATASET_KIND_IMAGE_SET);
  EXPECT_EQ(request.name_prefix(), "site A/");

  v1::ListDatasetsRequest by_number;
  ASSERT_TRUE(BuildRestRequest(list, {}, {{"kind", "1"}}, "", &by_number).ok());
  EXPECT_EQ(by_number.kind(), v1::DATASET_KIND_POINT_CLOUD);
}

TEST(JsonTranscoding, BadQueryValuesNameTheParameterAndValue) {
  const RestRoute& list = Route("GET", "/v1/jobs");
  struct Case {
    QueryParams query;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{{"pageSize", "ten"}}, "query parameter 'pageSize': 'ten'"},
      {{{"pageSize", "99999999999"}}, "query parameter 'pageSize': '99999999999'"},
      {{{"pageSize", ""}}, "query parameter 'pageSize'"},
      {{{"state", "DONE"}}, "'DONE' is not a value of asbuilt.v1.JobState"},
      {{{"state", "77"}}, "'77' is not a value of asbuilt.v1.JobState"},
      {{{"pagesize", "1"}},
       "unknown query parameter 'pagesize' for GET /v1/jobs (it takes pageSize, pageToken, state, type)"},
      {{{"pageSize", "1"}, {"pageSize", "2"}}, "query parameter 'pageSize' given more than once"},
  };
  for (const Case& c : cases) {
    v1::ListJobsRequest request;
    const grpc::Status status = BuildRestRequest(list, {}, c.query, "", &request);
    ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.expected;
    EXPECT_NE(status.error_message().find(c.expected), std::string::npos) << status.error_message();
  }
  v1::GetJobRequest get;
  const grpc::Status none = BuildRestRequest(Route("GET", "/v1/jobs/j"), {{"id", "j"}}, {{"x", "1"}}, "", &get);
  EXPECT_NE(none.error_message().find("(it takes none)"), std::string::npos) << none.error_message();
}

TEST(JsonTranscoding, UnsignedOffsetRejectsNegative) {
  const RestRoute& download = Route("GET", "/v1/datasets/d:download");
  v1::DownloadDatasetRequest request;
  const grpc::Status negative = BuildRestRequest(download, {{"id", "d"}}, {{"offset", "-1"}}, "", &request);
  EXPECT_EQ(negative.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_TRUE(BuildRestRequest(download, {{"id", "d"}}, {{"offset", "18446744073709551615"}}, "", &request).ok());
  EXPECT_EQ(request.offset(), 18446744073709551615ull);
  EXPECT_EQ(request.id(), "d");
}

TEST(JsonTranscoding, JsonBodyThenPathWins) {
  const RestRoute& cancel = Route("POST", "/v1/jobs/j1:cancel");
  v1::CancelJobRequest request;
  ASSERT_TRUE(BuildRestRequest(cancel, {{"id", "j1"}}, {}, R"({"id": "other"})", &request).ok());
  EXPECT_EQ(request.id(), "j1");
  v1::CancelJobRequest empty_body;
  ASSERT_TRUE(BuildRestRequest(cancel, {{"id", "j2"}}, {}, "  \n", &empty_body).ok());
  EXPECT_EQ(empty_body.id(), "j2");
}

TEST(JsonTranscoding, SubmitJobBodyUsesTheJsonMapping) {
  const RestRoute& submit = Route("POST", "/v1/jobs");
  v1::SubmitJobRequest request;
  const std::string body = R"({"type": "JOB_TYPE_FIT_PIPES", "inputs": [{"datasetId": "ds_1"}],
      "seeds": [{"objectId": "P7", "points": [{"x": 500000.001, "y": 4000000.002, "z": 1.5}]}], "priority": 3})";
  ASSERT_TRUE(BuildRestRequest(submit, {}, {}, body, &request).ok());
  EXPECT_EQ(request.type(), v1::JOB_TYPE_FIT_PIPES);
  ASSERT_EQ(request.inputs_size(), 1);
  EXPECT_EQ(request.inputs(0).dataset_id(), "ds_1");
  ASSERT_EQ(request.seeds_size(), 1);
  EXPECT_EQ(request.seeds(0).object_id(), "P7");
  EXPECT_DOUBLE_EQ(request.seeds(0).points(0).x(), 500000.001);  // georeferenced doubles kept to the mm
  EXPECT_DOUBLE_EQ(request.seeds(0).points(0).y(), 4000000.002);
  EXPECT_EQ(request.priority(), 3);
}

TEST(JsonTranscoding, MalformedJsonIsInvalidArgumentNamingTheProblem) {
  const RestRoute& submit = Route("POST", "/v1/jobs");
  struct Case {
    std::string body;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{{"{\"type\": ", "malformed JSON body for asbuilt.v1.SubmitJobRequest"},
                                         {"{\"tpye\": \"JOB_TYPE_MEASURE\"}", "tpye"},
                                         {"{\"type\": \"JOB_TYPE_NOPE\"}", "JOB_TYPE_NOPE"},
                                         {"{\"priority\": \"high\"}", "priority"},
                                         {"[1, 2]", "malformed JSON body"}}) {
    v1::SubmitJobRequest request;
    const grpc::Status status = BuildRestRequest(submit, {}, {}, c.body, &request);
    ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.body;
    EXPECT_NE(status.error_message().find(c.expected), std::string::npos) << status.error_message();
  }
}

TEST(JsonTranscoding, RawBodyGoesIntoTheChunkWithItsOffset) {
  const RestRoute& chunk = Route("PUT", "/v1/uploads/up_1");
  v1::UploadChunkRequest request;
  const std::string bytes("\x00\xff\x01 binary\n", 10);
  ASSERT_TRUE(BuildRestRequest(chunk, {{"upload_id", "up_1"}}, {{"offset", "1048576"}}, bytes, &request).ok());
  EXPECT_EQ(request.upload_id(), "up_1");
  EXPECT_EQ(request.chunk().offset(), 1048576u);
  EXPECT_EQ(request.chunk().data(), bytes);
}

TEST(JsonTranscoding, MessagesPrintCamelCaseEnumNamesAndDefaults) {
  v1::Job job;
  job.set_id("job_1");
  job.set_state(v1::JOB_STATE_RUNNING);
  job.set_fraction(0.0);
  job.add_output_dataset_ids("ds_2");
  const std::string json = MessageToJson(job);
  EXPECT_NE(json.find("\"id\":\"job_1\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"state\":\"JOB_STATE_RUNNING\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"fraction\":0"), std::string::npos) << json;  // defaults included
  EXPECT_NE(json.find("\"outputDatasetIds\":[\"ds_2\"]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"attempts\":0"), std::string::npos) << json;
}

}  // namespace
}  // namespace asbuilt::gateway
