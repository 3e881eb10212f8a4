// The whole path a user takes, against the real asbuiltd binary on loopback:
// upload -> submit -> watch -> fetch over native gRPC, over plain HTTP/JSON
// (the REST routes), and over gRPC-web framed by hand as a browser frames it.
// Eigen (through running_server.h) before httplib.h, whose system headers
// define macros that break Eigen's templates when they come first.
#include "tests/server/running_server.h"

#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>

#include "server/storage/sha256.h"
#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

using nlohmann::json;

class ApiEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server_.Start()); }

  httplib::Client Http() {
    httplib::Client client("127.0.0.1", server_.http_port());
    client.set_read_timeout(60, 0);
    return client;
  }

  TempDir dir_;
  RunningServer server_{dir_.File("data"), dir_.File("asbuiltd.log")};
};

TEST_F(ApiEndToEnd, NativeGrpcUploadSubmitWatchFetch) {
  const std::string bytes = WriteRoomPly(dir_.File("room.ply"), 50'000);
  v1::UploadStatus status;
  std::string upload_id;
  const grpc::Status uploaded = StreamUpload(*server_.datasets, bytes, "room.ply", &status, &upload_id);
  ASSERT_TRUE(uploaded.ok()) << uploaded.error_message();
  // The upload id came first, in the initial metadata.
  EXPECT_EQ(upload_id, status.upload_id());
  ASSERT_TRUE(status.complete());
  EXPECT_EQ(status.dataset().metadata().point_cloud().point_count(), 5u * 100 * 100);

  v1::SubmitJobRequest submit;
  submit.set_type(v1::JOB_TYPE_PREPROCESS);
  submit.add_inputs()->set_dataset_id(status.dataset().id());
  submit.mutable_params()->mutable_preprocess()->set_voxel_size(0.2);
  submit.mutable_params()->mutable_preprocess()->mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
  v1::Job job;
  {
    auto context = CallContext();
    const grpc::Status st = server_.jobs->SubmitJob(context.get(), submit, &job);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  std::vector<v1::JobEvent> events;
  {
    auto context = CallContext();
    v1::WatchJobRequest watch;
    watch.set_id(job.id());
    auto reader = server_.jobs->WatchJob(context.get(), watch);
    v1::JobEvent event;
    while (reader->Read(&event)) events.push_back(event);
    ASSERT_TRUE(reader->Finish().ok());
  }
  ASSERT_FALSE(events.empty());
  ASSERT_EQ(events.back().state(), v1::JOB_STATE_SUCCEEDED) << events.back().error().reason();
  bool saw_normals_message = false;
  for (const auto& e : events) {
    for (const auto& m : e.new_messages()) saw_normals_message |= m.text().find("normals") != std::string::npos;
  }
  EXPECT_TRUE(saw_normals_message);
  for (const auto& artifact : events.back().artifacts()) {
    auto context = CallContext();
    v1::DownloadArtifactRequest request;
    request.set_job_id(job.id());
    request.set_name(artifact.name());
    auto reader = server_.artifacts->DownloadArtifact(context.get(), request);
    std::string data;
    v1::DataChunk chunk;
    while (reader->Read(&chunk)) data += chunk.data();
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_EQ(storage::Sha256Hex(data), artifact.sha256()) << artifact.name();
    const auto& initial = context->GetServerInitialMetadata();
    const auto media = initial.find("asbuilt-media-type");
    ASSERT_NE(media, initial.end());
    EXPECT_EQ(std::string(media->second.data(), media->second.size()), artifact.media_type());
  }
}

TEST_F(ApiEndToEnd, RestJsonUploadSubmitWatchFetch) {
  httplib::Client http = Http();
  const std::string bytes = WriteRoomPly(dir_.File("room.ply"), 20'000);
  json create = {{"header",
                  {{"name", "room via REST.ply"},
                   {"kind", "DATASET_KIND_POINT_CLOUD"},
                   {"totalSize", std::to_string(bytes.size())},
                   {"sha256", storage::Sha256Hex(bytes)}}}};
  auto created = http.Post("/v1/uploads", create.dump(), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 200) << created->body;
  const std::string upload_id = json::parse(created->body).at("uploadId");
  const size_t half = bytes.size() / 2;
  auto first = http.Put("/v1/uploads/" + upload_id + "?offset=0", bytes.substr(0, half), "application/octet-stream");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(json::parse(first->body).at("acknowledgedOffset"), std::to_string(half));
  auto rest = http.Put("/v1/uploads/" + upload_id + "?offset=" + std::to_string(half), bytes.substr(half),
                       "application/octet-stream");
  ASSERT_TRUE(rest);
  ASSERT_EQ(rest->status, 200) << rest->body;
  const json done = json::parse(rest->body);
  ASSERT_TRUE(done.at("complete").get<bool>());
  const std::string dataset_id = done.at("dataset").at("id");
  EXPECT_EQ(done.at("dataset").at("sha256"), storage::Sha256Hex(bytes));

  auto dataset = http.Get("/v1/datasets/" + dataset_id);
  ASSERT_TRUE(dataset);
  ASSERT_EQ(dataset->status, 200);
  // 5 faces of 63 x 63 points (WriteRoomPly rounds to square faces).
  EXPECT_EQ(json::parse(dataset->body).at("metadata").at("pointCloud").at("pointCount"), "19845");

  json submit = {{"type", "JOB_TYPE_PREPROCESS"},
                 {"inputs", {{{"datasetId", dataset_id}}}},
                 {"params", {{"preprocess", {{"voxelSize", 0.25}, {"mortonSort", true}}}}}};
  auto submitted = http.Post("/v1/jobs", submit.dump(), "application/json");
  ASSERT_TRUE(submitted);
  ASSERT_EQ(submitted->status, 200) << submitted->body;
  const std::string job_id = json::parse(submitted->body).at("id");

  auto watched = http.Get("/v1/jobs/" + job_id + ":watch");
  ASSERT_TRUE(watched);
  ASSERT_EQ(watched->status, 200) << watched->body;
  EXPECT_EQ(watched->get_header_value("Content-Type").rfind("application/x-ndjson", 0), 0u);
  std::vector<json> events;
  std::istringstream lines(watched->body);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) events.push_back(json::parse(line));
  }
  ASSERT_FALSE(events.empty());
  ASSERT_EQ(events.back().at("state"), "JOB_STATE_SUCCEEDED") << events.back().dump();

  auto listed = http.Get("/v1/jobs/" + job_id + "/artifacts");
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed->status, 200);
  const json artifacts = json::parse(listed->body).at("artifacts");
  ASSERT_GE(artifacts.size(), 2u);
  for (const auto& a : artifacts) {
    auto file = http.Get("/v1/jobs/" + job_id + "/artifacts/" + a.at("name").get<std::string>());
    ASSERT_TRUE(file);
    ASSERT_EQ(file->status, 200);
    EXPECT_EQ(storage::Sha256Hex(file->body), a.at("sha256")) << a.dump();
    EXPECT_EQ(file->get_header_value("Content-Type"), a.at("mediaType")) << a.dump();
  }
}

TEST_F(ApiEndToEnd, RestErrorsCarryTheGrpcCodeAndTheFieldAndTheServerKeepsServing) {
  httplib::Client http = Http();
  auto unknown = http.Get("/v1/jobs/job_00000000000000000000000000000000");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(json::parse(unknown->body).at("error").at("status"), "NOT_FOUND");

  auto malformed = http.Post("/v1/jobs", "{\"type\": ", "application/json");
  ASSERT_TRUE(malformed);
  EXPECT_EQ(malformed->status, 400) << malformed->body;

  auto wrong_type = http.Post("/v1/jobs", "<job/>", "application/xml");
  ASSERT_TRUE(wrong_type);
  EXPECT_EQ(wrong_type->status, 415) << wrong_type->body;

  json absurd = {{"type", "JOB_TYPE_PREPROCESS"},
                 {"inputs", {{{"datasetId", "ds_00000000000000000000000000000000"}}}},
                 {"params", {{"preprocess", {{"voxelSize", -3}}}}}};
  auto refused = http.Post("/v1/jobs", absurd.dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  EXPECT_NE(refused->body.find("params.preprocess.voxel_size"), std::string::npos) << refused->body;

  auto traversal = http.Get("/v1/jobs/job_00000000000000000000000000000000/artifacts/..%2F..%2Fetc%2Fpasswd");
  ASSERT_TRUE(traversal);
  EXPECT_TRUE(traversal->status == 400 || traversal->status == 404) << traversal->status;

  auto oversized = http.Post("/v1/jobs", std::string(9 << 20, ' '), "application/json");
  if (oversized) {
    EXPECT_EQ(oversized->status, 413);  // or the connection is closed on it
  }

  auto healthz = http.Get("/healthz");
  ASSERT_TRUE(healthz);
  EXPECT_EQ(healthz->status, 200);
  auto metrics = http.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("asbuilt_rpc_requests_total"), std::string::npos);
  EXPECT_NE(metrics->body.find("asbuilt_queue_jobs"), std::string::npos);
}

TEST_F(ApiEndToEnd, EveryJobTypesParametersAreValidatedNamingTheField) {
  httplib::Client http = Http();
  const std::string ds = "ds_00000000000000000000000000000000";
  const json input = {{{"datasetId", ds}}};
  const std::vector<std::pair<json, std::string>> cases = {
      {{{"type", "JOB_TYPE_RECONSTRUCT"}, {"inputs", input}, {"params", {{"reconstruct", {{"maxFeatures", 5}}}}}},
       "params.reconstruct.max_features"},
      {{{"type", "JOB_TYPE_PREPROCESS"}, {"inputs", input}, {"params", {{"preprocess", {{"voxelSize", "NaN"}}}}}},
       "params.preprocess.voxel_size"},
      {{{"type", "JOB_TYPE_SEGMENT"}, {"inputs", input}, {"params", {{"segment", {{"regionGrowing", {{"k", 1}}}}}}}},
       "params.segment.region_growing.k"},
      {{{"type", "JOB_TYPE_FIT_PIPES"}, {"inputs", input}, {"params", {{"fitPipes", {{"snapTolerance", 7}}}}}},
       "params.fit_pipes.snap_tolerance"},
      {{{"type", "JOB_TYPE_MEASURE"},
        {"inputs", input},
        {"seeds",
         {{{"role", "SEED_ROLE_GROUND"}, {"points", {{{"x", 0}, {"y", 0}, {"z", 0}}}}},
          {{"role", "SEED_ROLE_COMPONENT"}, {"points", {{{"x", 1}, {"y", 1}, {"z", 1}}}}}}},
        {"params", {{"measure", {{"coplanarAngleDeg", 90}}}}}},
       "params.measure.coplanar_angle_deg"},
      {{{"type", "JOB_TYPE_BIM_UPDATE"}, {"inputs", input}, {"params", {{"bimUpdate", {{"voxelSize", 0.01}}}}}},
       "params.bim_update.design"},
      {{{"type", "JOB_TYPE_MEASURE"}, {"inputs", input}}, "seeds"},
      {{{"type", "JOB_TYPE_PREPROCESS"}, {"inputs", json::array()}}, "inputs"},
  };
  for (const auto& [body, field] : cases) {
    auto reply = http.Post("/v1/jobs", body.dump(), "application/json");
    ASSERT_TRUE(reply);
    EXPECT_EQ(reply->status, 400) << body.dump() << " -> " << reply->body;
    EXPECT_NE(reply->body.find(field), std::string::npos) << body.dump() << " -> " << reply->body;
  }
}

// gRPC-web framing as a browser does it: flag byte, 4-byte big-endian length, message.
std::string Frame(const google::protobuf::Message& message) {
  const std::string body = message.SerializeAsString();
  std::string out(5, '\0');
  out[1] = static_cast<char>((body.size() >> 24) & 0xFF);
  out[2] = static_cast<char>((body.size() >> 16) & 0xFF);
  out[3] = static_cast<char>((body.size() >> 8) & 0xFF);
  out[4] = static_cast<char>(body.size() & 0xFF);
  return out + body;
}

// application/grpc-web-text is standard base64 (with padding) of the frames.
std::string Base64Encode(const std::string& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint32_t{static_cast<unsigned char>(in[i])} << 16) |
                       (uint32_t{static_cast<unsigned char>(in[i + 1])} << 8) | static_cast<unsigned char>(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += kAlphabet[(v >> (6 * k)) & 63];
  }
  if (i < in.size()) {
    uint32_t v = uint32_t{static_cast<unsigned char>(in[i])} << 16;
    if (i + 1 < in.size()) v |= uint32_t{static_cast<unsigned char>(in[i + 1])} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string Base64Decode(const std::string& in) {
  std::string out;
  uint32_t bits = 0;
  int count = 0;
  for (char c : in) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    if (v < 0) continue;  // padding, and the boundaries between concatenated chunks
    bits = (bits << 6) | static_cast<uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return out;
}

struct GrpcWebReply {
  std::vector<std::string> messages;
  std::string trailers;
};

GrpcWebReply Unframe(const std::string& body) {
  GrpcWebReply reply;
  size_t at = 0;
  while (at + 5 <= body.size()) {
    const auto flag = static_cast<unsigned char>(body[at]);
    const size_t n = (size_t{static_cast<unsigned char>(body[at + 1])} << 24) |
                     (size_t{static_cast<unsigned char>(body[at + 2])} << 16) |
                     (size_t{static_cast<unsigned char>(body[at + 3])} << 8) | static_cast<unsigned char>(body[at + 4]);
    EXPECT_LE(at + 5 + n, body.size());
    const std::string payload = body.substr(at + 5, n);
    if (flag & 0x80) {
      reply.trailers += payload;
    } else {
      reply.messages.push_back(payload);
    }
    at += 5 + n;
  }
  EXPECT_EQ(at, body.size());
  return reply;
}

TEST_F(ApiEndToEnd, GrpcWebUnaryAndServerStreamingFramedByHand) {
  httplib::Client http = Http();
  httplib::Headers headers = {{"X-Grpc-Web", "1"}, {"Origin", "http://localhost"}};
  auto health = http.Post("/asbuilt.v1.HealthService/Check", headers, Frame(v1::HealthCheckRequest()),
                          "application/grpc-web+proto");
  ASSERT_TRUE(health);
  ASSERT_EQ(health->status, 200);
  GrpcWebReply reply = Unframe(health->body);
  ASSERT_EQ(reply.messages.size(), 1u);
  v1::HealthCheckResponse response;
  ASSERT_TRUE(response.ParseFromString(reply.messages[0]));
  EXPECT_EQ(response.status(), v1::SERVING_STATUS_SERVING);
  EXPECT_NE(reply.trailers.find("grpc-status: 0"), std::string::npos) << reply.trailers;

  // Text mode (base64) with an error: the status is in the trailers.
  v1::GetJobRequest get;
  get.set_id("job_00000000000000000000000000000000");
  auto missing = http.Post("/asbuilt.v1.JobService/GetJob", headers, Base64Encode(Frame(get)),
                           "application/grpc-web-text");
  ASSERT_TRUE(missing);
  ASSERT_EQ(missing->status, 200);
  const std::string status_header = missing->get_header_value("grpc-status");
  std::string decoded_trailers;
  if (status_header.empty()) {
    GrpcWebReply text_reply = Unframe(Base64Decode(missing->body));
    decoded_trailers = text_reply.trailers;
  } else {
    decoded_trailers = "grpc-status: " + status_header;
  }
  EXPECT_NE(decoded_trailers.find("grpc-status: 5"), std::string::npos) << decoded_trailers;

  // Server streaming: WatchJob on a job, every event a data frame, then trailers.
  const std::string bytes = WriteRoomPly(dir_.File("room.ply"), 5'000);
  v1::UploadStatus status;
  ASSERT_TRUE(StreamUpload(*server_.datasets, bytes, "room.ply", &status).ok());
  v1::SubmitJobRequest submit;
  submit.set_type(v1::JOB_TYPE_PREPROCESS);
  submit.add_inputs()->set_dataset_id(status.dataset().id());
  submit.mutable_params()->mutable_preprocess()->set_remove_duplicates(true);
  auto submitted = http.Post("/asbuilt.v1.JobService/SubmitJob", headers, Frame(submit), "application/grpc-web+proto");
  ASSERT_TRUE(submitted);
  GrpcWebReply submit_reply = Unframe(submitted->body);
  ASSERT_EQ(submit_reply.messages.size(), 1u) << submit_reply.trailers;
  v1::Job job;
  ASSERT_TRUE(job.ParseFromString(submit_reply.messages[0]));
  v1::WatchJobRequest watch;
  watch.set_id(job.id());
  auto watched = http.Post("/asbuilt.v1.JobService/WatchJob", headers, Frame(watch), "application/grpc-web+proto");
  ASSERT_TRUE(watched);
  GrpcWebReply watch_reply = Unframe(watched->body);
  ASSERT_FALSE(watch_reply.messages.empty());
  v1::JobEvent last;
  ASSERT_TRUE(last.ParseFromString(watch_reply.messages.back()));
  EXPECT_EQ(last.state(), v1::JOB_STATE_SUCCEEDED) << last.error().reason();
  EXPECT_NE(watch_reply.trailers.find("grpc-status: 0"), std::string::npos) << watch_reply.trailers;

  // A frame whose message is not a SubmitJobRequest: INVALID_ARGUMENT, in
  // the trailers (or the trailers-only headers).
  std::string garbage_frame = std::string("\0\0\0\0\x07", 5) + "\xff\xff\xff\xff\x0f\x12\x34";
  auto garbage = http.Post("/asbuilt.v1.JobService/SubmitJob", headers, garbage_frame, "application/grpc-web+proto");
  ASSERT_TRUE(garbage);
  const std::string garbage_status = garbage->get_header_value("grpc-status").empty()
                                         ? Unframe(garbage->body).trailers
                                         : "grpc-status: " + garbage->get_header_value("grpc-status");
  EXPECT_NE(garbage_status.find("grpc-status: 3"), std::string::npos) << garbage_status;
}

TEST_F(ApiEndToEnd, MalformedProtobufOverNativeGrpcIsRefusedAndTheServerKeepsServing) {
  grpc::GenericStub generic(server_.channel());
  const std::string garbage = "\xff\xff\xff\xff\x0f\x12\x34";
  grpc::Slice slice(garbage.data(), garbage.size());
  grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer reply;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  grpc::Status status;
  generic.UnaryCall(&context, "/asbuilt.v1.JobService/SubmitJob", grpc::StubOptions(), &request, &reply,
                    [&](grpc::Status s) {
                      std::lock_guard<std::mutex> lock(mutex);
                      status = std::move(s);
                      done = true;
                      cv.notify_all();
                    });
  std::unique_lock<std::mutex> lock(mutex);
  cv.wait(lock, [&] { return done; });
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_NE(status.error_message().find("/asbuilt.v1.JobService/SubmitJob"), std::string::npos) << status.error_message();
  v1::HealthCheckResponse health;
  auto health_context = CallContext();
  EXPECT_TRUE(server_.health->Check(health_context.get(), v1::HealthCheckRequest(), &health).ok());
}

}  // namespace
}  // namespace asbuilt::testing
