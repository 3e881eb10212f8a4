// The gateway in front of the real Dataset, Job, Artifact and Health
// services (app::ServiceStack on a temporary data directory, behind an
// in-process gRPC server), driven only over HTTP: upload -> submit ->
// watch -> fetch with REST/JSON, and the same watch over gRPC-web framed
// by hand.
// First: Eigen (through the fixture) names a parameter _res, which
// <resolv.h>, included by httplib.h, defines as a macro.
#include "server/app/stack_test_fixture.h"

#include <httplib.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "asbuilt/v1/jobs.pb.h"
#include "server/gateway/gateway.h"
#include "server/gateway/gateway_test_util.h"
#include "server/gateway/grpc_web_framing.h"
#include "server/storage/sha256.h"

namespace asbuilt::gateway {
namespace {

using nlohmann::json;
using testing::HandFrame;
using testing::HandFrameBytes;
using testing::HandParseFrames;

class GatewayServicesTest : public app::testing::StackTest {
 protected:
  void SetUp() override {
    StackTest::SetUp();
    StartGateway();
  }
  void TearDown() override {
    if (gateway_) gateway_->Stop();
    StackTest::TearDown();
  }

  void StartGateway() {
    GatewayOptions options;
    options.port = 0;
    options.channel = server_.channel;
    options.threads = 8;
    options.metrics = [this] { return stack_->MetricsText(); };
    Result<std::unique_ptr<Gateway>> started = Gateway::Start(std::move(options));
    ASSERT_TRUE(started.ok()) << started.error().message;
    gateway_ = std::move(started.value());
  }

  httplib::Client Http() {
    httplib::Client client("127.0.0.1", gateway_->port());
    client.set_read_timeout(std::chrono::seconds(60));
    if (!token_.empty()) client.set_bearer_token_auth(token_.c_str());
    return client;
  }

  static json Json(const httplib::Result& response) {
    EXPECT_TRUE(response);
    if (!response) return json();
    return json::parse(response->body, nullptr, /*allow_exceptions=*/false);
  }

  // Uploads over REST: POST /v1/uploads, then PUT chunks; returns the dataset id.
  std::string UploadOverRest(const std::string& bytes, const std::string& name, size_t chunk) {
    const json create = {{"header",
                          {{"name", name},
                           {"kind", "DATASET_KIND_POINT_CLOUD"},
                           {"totalSize", std::to_string(bytes.size())},
                           {"sha256", storage::Sha256Hex(bytes)}}}};
    auto created = Http().Post("/v1/uploads", create.dump(), "application/json");
    EXPECT_EQ(created->status, 200) << created->body;
    const std::string upload_id = Json(created)["uploadId"];
    json last;
    for (size_t at = 0; at < bytes.size(); at += chunk) {
      auto put = Http().Put(("/v1/uploads/" + upload_id + "?offset=" + std::to_string(at)).c_str(),
                            bytes.substr(at, chunk), "application/octet-stream");
      EXPECT_EQ(put->status, 200) << put->body;
      last = Json(put);
      EXPECT_EQ(last["acknowledgedOffset"], std::to_string(std::min(bytes.size(), at + chunk)));
    }
    EXPECT_EQ(last["complete"], true) << last.dump();
    return last["dataset"]["id"];
  }

  std::string SubmitOverRest(const json& request) {
    auto submitted = Http().Post("/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(submitted->status, 200) << submitted->body;
    return Json(submitted)["id"];
  }

  // GET :watch, one JobEvent per line as it arrives.
  std::vector<json> WatchOverRest(const std::string& job_id, int* status) {
    std::vector<json> events;
    std::string buffer;
    auto response = Http().Get(
        ("/v1/jobs/" + job_id + ":watch").c_str(), httplib::Headers{},
        [&](const httplib::Response& head) {
          *status = head.status;
          EXPECT_EQ(head.get_header_value("Content-Type"), "application/x-ndjson");
          return true;
        },
        [&](const char* data, size_t size) {
          buffer.append(data, size);
          for (size_t newline; (newline = buffer.find('\n')) != std::string::npos; buffer.erase(0, newline + 1)) {
            events.push_back(json::parse(buffer.substr(0, newline), nullptr, false));
          }
          return true;
        });
    EXPECT_TRUE(response);
    EXPECT_TRUE(buffer.empty()) << "a partial line at the end: " << buffer;
    return events;
  }

  static json PreprocessRequest(const std::string& dataset_id, double voxel) {
    return {{"type", "JOB_TYPE_PREPROCESS"},
            {"inputs", {{{"datasetId", dataset_id}}}},
            {"params", {{"preprocess", {{"voxelSize", voxel}}}}}};
  }

  std::unique_ptr<Gateway> gateway_;
  std::string token_;
};

TEST_F(GatewayServicesTest, UploadSubmitWatchFetchOverRest) {
  const std::string bytes = app::testing::WriteFloorPly(tmp_.path() / "floor.ply", 40);
  const std::string dataset_id = UploadOverRest(bytes, "floor.ply", 20000);

  const json dataset = Json(Http().Get(("/v1/datasets/" + dataset_id).c_str()));
  EXPECT_EQ(dataset["kind"], "DATASET_KIND_POINT_CLOUD");
  EXPECT_EQ(dataset["sizeBytes"], std::to_string(bytes.size()));
  EXPECT_EQ(dataset["sha256"], storage::Sha256Hex(bytes));
  EXPECT_EQ(dataset["metadata"]["pointCloud"]["pointCount"], "1600");
  EXPECT_EQ(dataset["metadata"]["pointCloud"]["georeferenced"], true);

  // The file comes back byte for byte, whole and from an offset.
  auto download = Http().Get(("/v1/datasets/" + dataset_id + ":download").c_str());
  ASSERT_TRUE(download);
  EXPECT_EQ(download->status, 200);
  EXPECT_EQ(download->get_header_value("Content-Length"), std::to_string(bytes.size()));
  EXPECT_EQ(download->get_header_value("Content-Type"), "application/octet-stream");
  EXPECT_TRUE(download->body == bytes);
  auto tail = Http().Get(("/v1/datasets/" + dataset_id + ":download?offset=1000").c_str());
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->status, 200);
  EXPECT_TRUE(tail->body == bytes.substr(1000));
  // An API download ignores Range (resumes use ?offset) rather than cut it.
  auto ranged = Http().Get(("/v1/datasets/" + dataset_id + ":download").c_str(), {{"Range", "bytes=0-9"}});
  ASSERT_TRUE(ranged);
  EXPECT_EQ(ranged->status, 200);
  EXPECT_EQ(ranged->body.size(), bytes.size());

  const std::string job_id = SubmitOverRest(PreprocessRequest(dataset_id, 0.5));
  int watch_status = 0;
  const std::vector<json> events = WatchOverRest(job_id, &watch_status);
  EXPECT_EQ(watch_status, 200);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events.front()["jobId"], job_id);
  EXPECT_EQ(events.back()["state"], "JOB_STATE_SUCCEEDED") << events.back().dump();
  ASSERT_FALSE(events.back()["artifacts"].empty());

  const json listed = Json(Http().Get(("/v1/jobs/" + job_id + "/artifacts").c_str()));
  ASSERT_FALSE(listed["artifacts"].empty()) << listed.dump();
  for (const json& artifact : listed["artifacts"]) {
    const std::string name = artifact["name"];
    auto fetched = Http().Get(("/v1/jobs/" + job_id + "/artifacts/" + name).c_str());
    ASSERT_TRUE(fetched);
    EXPECT_EQ(fetched->status, 200) << name;
    EXPECT_EQ(fetched->get_header_value("Content-Type"), artifact["mediaType"]) << name;
    EXPECT_EQ(fetched->get_header_value("Content-Disposition"), "attachment; filename=\"" + name + "\"");
    EXPECT_EQ(std::to_string(fetched->body.size()), artifact["sizeBytes"]) << name;
    EXPECT_EQ(storage::Sha256Hex(fetched->body), artifact["sha256"]) << name;
  }

  const json job = Json(Http().Get(("/v1/jobs/" + job_id).c_str()));
  EXPECT_EQ(job["state"], "JOB_STATE_SUCCEEDED");
  EXPECT_EQ(job["spec"]["params"]["preprocess"]["voxelSize"], 0.5);
  // A finished job cannot be cancelled: FAILED_PRECONDITION -> 400.
  auto cancel = Http().Post(("/v1/jobs/" + job_id + ":cancel").c_str(), "", "application/json");
  ASSERT_TRUE(cancel);
  EXPECT_EQ(cancel->status, 400);
  EXPECT_EQ(Json(cancel)["error"]["status"], "FAILED_PRECONDITION") << cancel->body;
}

TEST_F(GatewayServicesTest, ListsPageWithQueryParameters) {
  const std::string bytes = app::testing::WriteFloorPly(tmp_.path() / "a.ply", 10);
  std::set<std::string> uploaded;
  for (const char* name : {"site-a-1.ply", "site-a-2.ply", "site-b-1.ply"}) {
    uploaded.insert(UploadOverRest(bytes, name, 1 << 20));
  }
  std::set<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    const std::string target = "/v1/datasets?pageSize=2" + (token.empty() ? "" : "&pageToken=" + token);
    const json page = Json(Http().Get(target.c_str()));
    ASSERT_TRUE(page.contains("datasets")) << page.dump();
    EXPECT_LE(page["datasets"].size(), 2u);
    for (const json& dataset : page["datasets"]) seen.insert(dataset["id"].get<std::string>());
    token = page["nextPageToken"];
    ++pages;
  } while (!token.empty() && pages < 5);
  EXPECT_EQ(pages, 2);
  EXPECT_EQ(seen, uploaded);
  const json prefixed = Json(Http().Get("/v1/datasets?namePrefix=site-a-&kind=DATASET_KIND_POINT_CLOUD"));
  EXPECT_EQ(prefixed["datasets"].size(), 2u) << prefixed.dump();
  const json images = Json(Http().Get("/v1/datasets?kind=DATASET_KIND_IMAGE_SET"));
  EXPECT_TRUE(images["datasets"].empty()) << images.dump();
}

TEST_F(GatewayServicesTest, ServiceErrorsMapToHttpWithTheirMessages) {
  auto missing = Http().Get("/v1/datasets/ds_00000000000000000000000000000000");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  const json error = Json(missing)["error"];
  EXPECT_EQ(error["code"], 5);
  EXPECT_EQ(error["status"], "NOT_FOUND");
  EXPECT_NE(error["message"].get<std::string>().find("ds_00000000000000000000000000000000"), std::string::npos);

  auto bad_id = Http().Get("/v1/jobs/bad%20id");  // decoded: "bad id", not an id
  ASSERT_TRUE(bad_id);
  EXPECT_EQ(bad_id->status, 400);

  const std::string dataset_id = UploadCloud("floor.ply", 10);
  auto absurd = Http().Post("/v1/jobs", PreprocessRequest(dataset_id, -1.0).dump(), "application/json");
  ASSERT_TRUE(absurd);
  EXPECT_EQ(absurd->status, 400);
  EXPECT_EQ(Json(absurd)["error"]["status"], "INVALID_ARGUMENT");
  EXPECT_NE(absurd->body.find("params.preprocess.voxel_size"), std::string::npos) << absurd->body;

  auto missing_watch = Http().Get("/v1/jobs/job_00000000000000000000000000000000:watch");
  ASSERT_TRUE(missing_watch);
  EXPECT_EQ(missing_watch->status, 404) << missing_watch->body;
  auto missing_artifact = Http().Get("/v1/jobs/job_00000000000000000000000000000000/artifacts/report.json");
  ASSERT_TRUE(missing_artifact);
  EXPECT_EQ(missing_artifact->status, 404) << missing_artifact->body;
  auto traversal_name = Http().Get("/v1/jobs/job_1/artifacts/..");
  ASSERT_TRUE(traversal_name);
  EXPECT_EQ(traversal_name->status, 400) << traversal_name->body;

  // A chunk that skips ahead names the next expected offset.
  const json create = {{"header", {{"name", "x.ply"}, {"kind", "DATASET_KIND_POINT_CLOUD"}, {"totalSize", "100"}}}};
  const std::string upload_id = Json(Http().Post("/v1/uploads", create.dump(), "application/json"))["uploadId"];
  auto gap = Http().Put(("/v1/uploads/" + upload_id + "?offset=50").c_str(), std::string(10, 'x'),
                        "application/octet-stream");
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->status, 400);
  EXPECT_EQ(Json(gap)["error"]["status"], "FAILED_PRECONDITION") << gap->body;
  auto cancelled = Http().Delete(("/v1/uploads/" + upload_id).c_str());
  ASSERT_TRUE(cancelled);
  EXPECT_EQ(cancelled->status, 200) << cancelled->body;
  auto gone = Http().Get(("/v1/uploads/" + upload_id).c_str());
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404) << gone->body;
}

// Frames of a grpc-web response body, data frames parsed as T.
template <typename T>
std::vector<T> DataMessages(const std::vector<HandFrame>& frames) {
  std::vector<T> messages;
  for (const HandFrame& frame : frames) {
    if (frame.flags != 0x00) continue;
    T message;
    EXPECT_TRUE(message.ParseFromString(frame.payload));
    messages.push_back(message);
  }
  return messages;
}

TEST_F(GatewayServicesTest, GrpcWebServerStreamingWatchBinaryAndText) {
  const std::string dataset_id = UploadCloud("floor.ply", 30);
  v1::SubmitJobRequest request = Preprocess(dataset_id);
  request.mutable_params()->mutable_preprocess()->set_voxel_size(0.5);
  const v1::Job job = Submit(request);
  v1::WatchJobRequest watch;
  watch.set_id(job.id());

  auto binary = Http().Post("/asbuilt.v1.JobService/WatchJob", {{"X-Grpc-Web", "1"}},
                            HandFrameBytes(0x00, watch.SerializeAsString()), "application/grpc-web+proto");
  ASSERT_TRUE(binary);
  EXPECT_EQ(binary->status, 200);
  EXPECT_EQ(binary->get_header_value("Content-Type"), "application/grpc-web+proto");
  const std::vector<HandFrame> frames = HandParseFrames(binary->body);
  ASSERT_GE(frames.size(), 3u);  // snapshot, final event, trailers
  EXPECT_EQ(frames.back().flags, 0x80);
  EXPECT_NE(frames.back().payload.find("grpc-status: 0\r\n"), std::string::npos) << frames.back().payload;
  for (size_t i = 0; i + 1 < frames.size(); ++i) EXPECT_EQ(frames[i].flags, 0x00);
  const std::vector<v1::JobEvent> events = DataMessages<v1::JobEvent>(frames);
  EXPECT_EQ(events.front().job_id(), job.id());
  EXPECT_EQ(events.back().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_FALSE(events.back().artifacts().empty());

  // The job is final now: the text variant gets snapshot + trailers.
  auto text = Http().Post("/asbuilt.v1.JobService/WatchJob", {{"X-Grpc-Web", "1"}},
                          Base64Encode(HandFrameBytes(0x00, watch.SerializeAsString())), "application/grpc-web-text");
  ASSERT_TRUE(text);
  EXPECT_EQ(text->get_header_value("Content-Type"), "application/grpc-web-text+proto");
  Result<std::string> decoded = Base64Decode(text->body);  // concatenated padded pieces, one per frame
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  const std::vector<HandFrame> text_frames = HandParseFrames(*decoded);
  ASSERT_GE(text_frames.size(), 2u);
  EXPECT_EQ(DataMessages<v1::JobEvent>(text_frames).back().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_NE(text_frames.back().payload.find("grpc-status: 0\r\n"), std::string::npos);

  v1::GetJobRequest unknown;
  unknown.set_id("job_00000000000000000000000000000000");
  auto missing = Http().Post("/asbuilt.v1.JobService/GetJob", {{"X-Grpc-Web", "1"}},
                             HandFrameBytes(0x00, unknown.SerializeAsString()), "application/grpc-web+proto");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 200);
  EXPECT_EQ(missing->get_header_value("grpc-status"), "5");
  EXPECT_NE(PercentDecodeGrpcMessage(missing->get_header_value("grpc-message")).find(unknown.id()), std::string::npos);
  EXPECT_TRUE(missing->body.empty());
}

// A stack whose job workers never start: a submitted job stays queued, so
// its watch stream stays open until a deadline or the gateway's Stop().
class GatewayQueuedJobTest : public GatewayServicesTest {
 protected:
  void SetUp() override {
    auto stack = app::ServiceStack::Open(tmp_.path() / "data", Options());
    ASSERT_TRUE(stack.ok()) << stack.error().ToString();
    stack_ = std::move(*stack);  // no Start(): nothing claims jobs
    auto server = app::StartInProcessServer(*stack_);
    ASSERT_TRUE(server.ok()) << server.error().ToString();
    server_ = std::move(*server);
    datasets_ = v1::DatasetService::NewStub(server_.channel);
    jobs_ = v1::JobService::NewStub(server_.channel);
    StartGateway();
  }
};

TEST_F(GatewayQueuedJobTest, OpenStreamsEndOnDeadlineAndOnStop) {
  const std::string dataset_id = UploadCloud("floor.ply", 10);
  v1::SubmitJobRequest request = Preprocess(dataset_id);
  request.mutable_params()->mutable_preprocess()->set_voxel_size(0.5);
  const v1::Job job = Submit(request);
  v1::WatchJobRequest watch;
  watch.set_id(job.id());

  auto timed = Http().Post("/asbuilt.v1.JobService/WatchJob", {{"X-Grpc-Web", "1"}, {"grpc-timeout", "300m"}},
                           HandFrameBytes(0x00, watch.SerializeAsString()), "application/grpc-web+proto");
  ASSERT_TRUE(timed);
  const std::vector<HandFrame> frames = HandParseFrames(timed->body);
  ASSERT_EQ(frames.size(), 2u);  // the queued snapshot, then trailers
  EXPECT_EQ(DataMessages<v1::JobEvent>(frames).front().state(), v1::JOB_STATE_QUEUED);
  EXPECT_NE(frames.back().payload.find("grpc-status: 4\r\n"), std::string::npos) << frames.back().payload;

  // A REST watch left open; Stop() must end it rather than wait for the job.
  std::atomic<int> lines{0};
  std::thread watcher([&] {
    httplib::Client client = Http();
    client.Get(("/v1/jobs/" + job.id() + ":watch").c_str(), [&](const char* data, size_t size) {
      lines += static_cast<int>(std::count(data, data + size, '\n'));
      return true;
    });
  });
  while (lines.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto metrics = Http().Get("/metrics");  // the open watch and this request
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("asbuilt_http_requests_in_flight 2\n"), std::string::npos) << metrics->body;
  gateway_->Stop();
  watcher.join();
  EXPECT_GE(lines.load(), 1);
}

class GatewayTokenTest : public GatewayServicesTest {
 protected:
  app::StackOptions Options() override {
    app::StackOptions options = GatewayServicesTest::Options();
    options.require_token = true;
    return options;
  }
};

TEST_F(GatewayTokenTest, AuthorizationHeaderIsForwarded) {
  constexpr const char* kSecret = "abt_gateway_0123456789abcdef0123456789abcdef";
  ASSERT_TRUE(stack_->store().AddApiToken("gateway-test", kSecret, 0).ok());
  auto anonymous = Http().Get("/v1/datasets");
  ASSERT_TRUE(anonymous);
  EXPECT_EQ(anonymous->status, 401);
  EXPECT_EQ(Json(anonymous)["error"]["status"], "UNAUTHENTICATED");
  token_ = kSecret;
  auto allowed = Http().Get("/v1/datasets");
  ASSERT_TRUE(allowed);
  EXPECT_EQ(allowed->status, 200) << allowed->body;
  // grpc-web carries it the same way; health needs none.
  auto web = Http().Post("/asbuilt.v1.DatasetService/ListDatasets", {{"X-Grpc-Web", "1"}}, HandFrameBytes(0x00, ""),
                         "application/grpc-web+proto");
  ASSERT_TRUE(web);
  EXPECT_NE(HandParseFrames(web->body).back().payload.find("grpc-status: 0\r\n"), std::string::npos);
  token_.clear();
  auto web_anonymous = Http().Post("/asbuilt.v1.DatasetService/ListDatasets", {{"X-Grpc-Web", "1"}},
                                   HandFrameBytes(0x00, ""), "application/grpc-web+proto");
  ASSERT_TRUE(web_anonymous);
  EXPECT_EQ(web_anonymous->get_header_value("grpc-status"), "16");
  auto healthz = Http().Get("/healthz");
  ASSERT_TRUE(healthz);
  EXPECT_EQ(healthz->status, 200);
}

TEST_F(GatewayServicesTest, MetricsIncludeTheStacksText) {
  ASSERT_EQ(Http().Get("/v1/jobs")->status, 200);
  // The call went through the real service: the stack's own RPC counters
  // see it (they count when the server side finishes, which may be just
  // after the client has its answer, so look a few times).
  std::string text;
  for (int attempt = 0; attempt < 200; ++attempt) {
    auto metrics = Http().Get("/metrics");
    ASSERT_TRUE(metrics);
    ASSERT_EQ(metrics->status, 200);
    text = metrics->body;
    const size_t rpc = text.find("asbuilt_rpc_requests_total{method=\"");
    if (rpc != std::string::npos && text.find("ListJobs", rpc) != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const size_t rpc = text.find("asbuilt_rpc_requests_total{method=\"");
  ASSERT_NE(rpc, std::string::npos) << text;
  EXPECT_NE(text.find("ListJobs", rpc), std::string::npos) << text;
  EXPECT_NE(text.find("asbuilt_http_requests_total{route=\"GET /v1/jobs\",code=\"200\"} 1"), std::string::npos)
      << text;
}

}  // namespace
}  // namespace asbuilt::gateway
