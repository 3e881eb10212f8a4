// The gateway end to end over loopback HTTP, forwarding to a real gRPC
// server with the real HealthService (the services with data are tested in
// gateway_services_test.cpp).
#include "server/gateway/gateway.h"

#include <httplib.h>

#include <gtest/gtest.h>

#include "asbuilt/v1/health.pb.h"
#include "server/gateway/gateway_test_util.h"
#include "server/gateway/grpc_web_framing.h"
#include "tests/support/test_support.h"

namespace asbuilt::gateway {
namespace {

using testing::HandFrame;
using testing::HandFrameBytes;
using testing::HandParseFrames;
using testing::HealthServer;

class GatewayTest : public ::testing::Test {
 protected:
  void Start(GatewayOptions options) {
    Result<std::unique_ptr<Gateway>> started = Gateway::Start(std::move(options));
    ASSERT_TRUE(started.ok()) << started.error().message;
    gateway_ = std::move(started.value());
  }
  void Start() { Start(backend_.Options()); }

  httplib::Client Client() {
    httplib::Client client("127.0.0.1", gateway_->port());
    client.set_read_timeout(std::chrono::seconds(20));
    return client;
  }

  // The frames of a binary grpc-web call with `message` as the request.
  httplib::Result GrpcWeb(const std::string& path, const std::string& message,
                          const std::string& content_type = "application/grpc-web+proto",
                          httplib::Headers headers = {}) {
    headers.emplace("X-Grpc-Web", "1");
    return Client().Post(path.c_str(), headers, HandFrameBytes(0x00, message), content_type.c_str());
  }

  HealthServer backend_;
  std::unique_ptr<Gateway> gateway_;
};

// --- /healthz and REST --------------------------------------------------

TEST_F(GatewayTest, HealthzFollowsTheHealthService) {
  Start();
  auto ok = Client().Get("/healthz");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(ok->body, "ok\n");
  backend_.health().SetServing(false);
  auto down = Client().Get("/healthz");
  ASSERT_TRUE(down);
  EXPECT_EQ(down->status, 503);
  EXPECT_EQ(down->body, "not serving\n");
}

TEST_F(GatewayTest, HealthzIs503WhenTheServiceIsUnreachable) {
  GatewayOptions options = backend_.Options();
  // A channel to a port nothing listens on: every call fails UNAVAILABLE.
  options.channel = grpc::CreateChannel("127.0.0.1:1", grpc::InsecureChannelCredentials());
  Start(std::move(options));
  auto down = Client().Get("/healthz");
  ASSERT_TRUE(down);
  EXPECT_EQ(down->status, 503);
  EXPECT_EQ(down->body.rfind("unavailable: ", 0), 0u) << down->body;
}

TEST_F(GatewayTest, RestGetReturnsProtobufJson) {
  Start();
  auto response = Client().Get("/v1/health");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);
  EXPECT_EQ(response->get_header_value("Content-Type"), "application/json");
  EXPECT_NE(response->body.find("\"status\":\"SERVING_STATUS_SERVING\""), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("\"version\":\"9.9.9\""), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("\"queuedJobs\":2"), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("\"runningJobs\":1"), std::string::npos) << response->body;
  EXPECT_EQ(response->get_header_value("X-Content-Type-Options"), "nosniff");
}

TEST_F(GatewayTest, MissingServiceIsUnimplemented501WithErrorBody) {
  Start();  // the backend has no JobService
  auto response = Client().Get("/v1/jobs/job_1");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 501);
  EXPECT_EQ(response->get_header_value("Content-Type"), "application/json");
  EXPECT_NE(response->body.find("{\"error\":{\"code\":12,\"message\":"), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("\"status\":\"UNIMPLEMENTED\""), std::string::npos) << response->body;
}

TEST_F(GatewayTest, UnknownRouteIs404AndWrongMethodIs405WithAllow) {
  Start();
  auto unknown = Client().Get("/v1/nothing/here");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_NE(unknown->body.find("\"status\":\"NOT_FOUND\""), std::string::npos) << unknown->body;
  EXPECT_NE(unknown->body.find("no REST route GET /v1/nothing/here"), std::string::npos) << unknown->body;

  auto wrong = Client().Delete("/v1/jobs");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 405);
  EXPECT_EQ(wrong->get_header_value("Allow"), "POST, GET");
  auto cancel_by_get = Client().Get("/v1/jobs/j1:cancel");
  ASSERT_TRUE(cancel_by_get);
  EXPECT_EQ(cancel_by_get->status, 405);
  auto healthz_post = Client().Post("/healthz", "", "text/plain");
  ASSERT_TRUE(healthz_post);
  EXPECT_EQ(healthz_post->status, 405);

  auto outside = Client().Get("/nothing");  // no static folder configured
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->status, 404);
}

TEST_F(GatewayTest, MalformedJsonIs400NamingTheProblem) {
  Start();
  auto response = Client().Post("/v1/jobs", "{\"type\": \"JOB_TYPE_MEASURE\",", "application/json");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 400);
  EXPECT_NE(response->body.find("\"status\":\"INVALID_ARGUMENT\""), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("malformed JSON body for asbuilt.v1.SubmitJobRequest"), std::string::npos)
      << response->body;
  auto unknown_field = Client().Post("/v1/jobs", "{\"priorty\": 1}", "application/json; charset=utf-8");
  ASSERT_TRUE(unknown_field);
  EXPECT_EQ(unknown_field->status, 400);
  EXPECT_NE(unknown_field->body.find("priorty"), std::string::npos) << unknown_field->body;
}

TEST_F(GatewayTest, BadQueryParameterIs400NamingIt) {
  Start();
  auto response = Client().Get("/v1/datasets?pageSize=lots");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 400);
  EXPECT_NE(response->body.find("query parameter 'pageSize': 'lots'"), std::string::npos) << response->body;
  auto unknown = Client().Get("/v1/health?verbose=1");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 400);
  EXPECT_NE(unknown->body.find("unknown query parameter 'verbose'"), std::string::npos) << unknown->body;
}

TEST_F(GatewayTest, WrongContentTypeIs415) {
  Start();
  auto response = Client().Post("/v1/jobs", "{}", "text/plain");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 415);
  EXPECT_NE(response->body.find("takes a JSON body"), std::string::npos) << response->body;
  auto grpc_web_json = Client().Post("/asbuilt.v1.HealthService/Check", "{}", "application/json");
  ASSERT_TRUE(grpc_web_json);
  EXPECT_EQ(grpc_web_json->status, 415);
}

TEST_F(GatewayTest, OversizedBodyIs413AndTheServerKeepsServing) {
  GatewayOptions options = backend_.Options();
  options.max_body_bytes = 1024;
  Start(std::move(options));
  auto response = Client().Post("/v1/jobs", std::string(4096, ' '), "application/json");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 413);
  EXPECT_NE(response->body.find("\"status\":\"RESOURCE_EXHAUSTED\""), std::string::npos) << response->body;
  EXPECT_NE(response->body.find("limit 1024 bytes"), std::string::npos) << response->body;
  auto grpc_web = GrpcWeb("/asbuilt.v1.HealthService/Check", std::string(2000, 'x'));
  ASSERT_TRUE(grpc_web);
  EXPECT_EQ(grpc_web->status, 413);
  auto after = Client().Get("/healthz");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

TEST_F(GatewayTest, OversizedHeadersAre431) {
  GatewayOptions options = backend_.Options();
  options.max_header_bytes = 1024;
  Start(std::move(options));
  httplib::Headers headers;
  for (int i = 0; i < 8; ++i) headers.emplace("X-Filler-" + std::to_string(i), std::string(200, 'a'));
  auto response = Client().Get("/v1/health", headers);
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 431);
  auto small = Client().Get("/v1/health");
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
}

// --- gRPC-web ------------------------------------------------------------

void ExpectOkTrailers(const HandFrame& frame) {
  EXPECT_EQ(frame.flags, 0x80);
  EXPECT_NE(frame.payload.find("grpc-status: 0\r\n"), std::string::npos) << frame.payload;
  EXPECT_NE(frame.payload.find("grpc-message: \r\n"), std::string::npos) << frame.payload;
}

TEST_F(GatewayTest, GrpcWebBinaryUnaryCall) {
  Start();
  auto response = GrpcWeb("/asbuilt.v1.HealthService/Check", "");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);
  EXPECT_EQ(response->get_header_value("Content-Type"), "application/grpc-web+proto");
  const std::vector<HandFrame> frames = HandParseFrames(response->body);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].flags, 0x00);
  v1::HealthCheckResponse health;
  ASSERT_TRUE(health.ParseFromString(frames[0].payload));
  EXPECT_EQ(health.status(), v1::SERVING_STATUS_SERVING);
  EXPECT_EQ(health.version(), "9.9.9");
  EXPECT_EQ(health.queued_jobs(), 2u);
  ExpectOkTrailers(frames[1]);
}

TEST_F(GatewayTest, GrpcWebTextUnaryCall) {
  Start();
  // Five zero bytes (a data frame with an empty HealthCheckRequest), base64.
  auto response = Client().Post("/asbuilt.v1.HealthService/Check", {{"X-Grpc-Web", "1"}}, "AAAAAAA=",
                                "application/grpc-web-text");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);
  EXPECT_EQ(response->get_header_value("Content-Type"), "application/grpc-web-text+proto");
  Result<std::string> bytes = Base64Decode(response->body);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  const std::vector<HandFrame> frames = HandParseFrames(*bytes);
  ASSERT_EQ(frames.size(), 2u);
  v1::HealthCheckResponse health;
  ASSERT_TRUE(health.ParseFromString(frames[0].payload));
  EXPECT_EQ(health.version(), "9.9.9");
  ExpectOkTrailers(frames[1]);
}

// Trailers-only: the status in the headers and nothing in the body.
void ExpectTrailersOnly(const httplib::Result& response, int code, const std::string& message_part) {
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);
  EXPECT_EQ(response->get_header_value("grpc-status"), std::to_string(code));
  const std::string message = PercentDecodeGrpcMessage(response->get_header_value("grpc-message"));
  EXPECT_NE(message.find(message_part), std::string::npos) << message;
  EXPECT_TRUE(response->body.empty());
}

TEST_F(GatewayTest, GrpcWebFailuresBeforeAnyMessageAreTrailersOnly) {
  Start();
  ExpectTrailersOnly(GrpcWeb("/asbuilt.v1.HealthService/Nope", ""), 12, "unknown method /asbuilt.v1.HealthService/Nope");
  ExpectTrailersOnly(GrpcWeb("/asbuilt.v1.DatasetService/UploadDataset", ""), 12, "CreateUpload");
  // The service exists in the API but not on this backend: gRPC's own UNIMPLEMENTED.
  ExpectTrailersOnly(GrpcWeb("/asbuilt.v1.JobService/GetJob", ""), 12, "");
  ExpectTrailersOnly(GrpcWeb("/asbuilt.v1.HealthService/Check", "", "application/grpc-web", {{"grpc-timeout", "x"}}),
                     3, "grpc-timeout");
}

TEST_F(GatewayTest, GrpcWebMalformedBodiesAreInvalidArgument) {
  Start();
  auto truncated = Client().Post("/asbuilt.v1.HealthService/Check", std::string("\x00\x00\x00\x00\x09zz", 7),
                                 "application/grpc-web+proto");
  ExpectTrailersOnly(truncated, 3, "byte 0: frame declares 9 bytes but 2 follow");
  auto two = Client().Post("/asbuilt.v1.HealthService/Check", HandFrameBytes(0, "") + HandFrameBytes(0, ""),
                           "application/grpc-web+proto");
  ExpectTrailersOnly(two, 3, "exactly one request message, the body has 2");
  auto none = Client().Post("/asbuilt.v1.HealthService/Check", "", "application/grpc-web+proto");
  ExpectTrailersOnly(none, 3, "the body has 0");
  auto compressed = Client().Post("/asbuilt.v1.HealthService/Check", HandFrameBytes(0x01, "zz"),
                                  "application/grpc-web+proto");
  ExpectTrailersOnly(compressed, 12, "compressed");
  auto bad_text = Client().Post("/asbuilt.v1.HealthService/Check", "AAA*AAA=", "application/grpc-web-text");
  ExpectTrailersOnly(bad_text, 3, "grpc-web-text body: base64: byte 3");
  // Not a HealthCheckRequest: the server's own parse failure, passed on.
  auto garbage = GrpcWeb("/asbuilt.v1.HealthService/Check", "\xff\xff\xff");
  ASSERT_TRUE(garbage);
  EXPECT_NE(garbage->get_header_value("grpc-status"), "0");
  EXPECT_NE(garbage->get_header_value("grpc-status"), "");
}

TEST_F(GatewayTest, GrpcWebNeedsPost) {
  Start();
  auto response = Client().Get("/asbuilt.v1.HealthService/Check");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 405);
  EXPECT_EQ(response->get_header_value("Allow"), "POST");
}

// --- CORS ----------------------------------------------------------------

TEST_F(GatewayTest, CorsPreflightAndActualRequests) {
  GatewayOptions options = backend_.Options();
  options.cors_origins = {"http://localhost:5173"};
  Start(std::move(options));
  httplib::Client client = Client();
  auto preflight = client.Options("/asbuilt.v1.HealthService/Check",
                                  {{"Origin", "http://localhost:5173"},
                                   {"Access-Control-Request-Method", "POST"},
                                   {"Access-Control-Request-Headers", "content-type,x-grpc-web,authorization"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 204);
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Origin"), "http://localhost:5173");
  const std::string allowed = preflight->get_header_value("Access-Control-Allow-Headers");
  for (const char* header : {"authorization", "content-type", "x-grpc-web", "x-user-agent", "grpc-timeout"}) {
    EXPECT_NE(allowed.find(header), std::string::npos) << header;
  }
  EXPECT_NE(preflight->get_header_value("Access-Control-Expose-Headers").find("grpc-status, grpc-message"),
            std::string::npos);

  auto refused = client.Options("/v1/health", {{"Origin", "https://evil.example"},
                                               {"Access-Control-Request-Method", "GET"}});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_FALSE(refused->has_header("Access-Control-Allow-Origin"));

  auto actual = client.Get("/v1/health", {{"Origin", "http://localhost:5173"}});
  ASSERT_TRUE(actual);
  EXPECT_EQ(actual->status, 200);
  EXPECT_EQ(actual->get_header_value("Access-Control-Allow-Origin"), "http://localhost:5173");
  auto web = GrpcWeb("/asbuilt.v1.HealthService/Check", "", "application/grpc-web+proto",
                     {{"Origin", "http://localhost:5173"}});
  ASSERT_TRUE(web);
  EXPECT_EQ(web->get_header_value("Access-Control-Allow-Origin"), "http://localhost:5173");
  auto other = client.Get("/v1/health", {{"Origin", "https://evil.example"}});
  ASSERT_TRUE(other);
  EXPECT_FALSE(other->has_header("Access-Control-Allow-Origin"));
}

TEST_F(GatewayTest, NoCorsHeadersByDefault) {
  Start();
  auto response = Client().Get("/v1/health", {{"Origin", "http://localhost:5173"}});
  ASSERT_TRUE(response);
  EXPECT_FALSE(response->has_header("Access-Control-Allow-Origin"));
  auto preflight = Client().Options("/v1/health", {{"Origin", "http://localhost:5173"},
                                                   {"Access-Control-Request-Method", "GET"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 403);
}

// --- /metrics ------------------------------------------------------------

TEST_F(GatewayTest, MetricsJoinTheDaemonsTextWithRequestCounters) {
  GatewayOptions options = backend_.Options();
  options.metrics = [] { return std::string("# TYPE asbuilt_jobs gauge\nasbuilt_jobs{state=\"queued\"} 2"); };
  Start(std::move(options));
  ASSERT_EQ(Client().Get("/v1/health")->status, 200);
  ASSERT_EQ(Client().Get("/v1/health")->status, 200);
  ASSERT_EQ(Client().Get("/v1/nope")->status, 404);
  ASSERT_EQ(GrpcWeb("/asbuilt.v1.HealthService/Check", "")->status, 200);
  auto metrics = Client().Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_EQ(metrics->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  const std::string& text = metrics->body;
  EXPECT_NE(text.find("asbuilt_jobs{state=\"queued\"} 2\n# HELP asbuilt_http_requests_total"), std::string::npos) << text;
  EXPECT_NE(text.find("asbuilt_http_requests_total{route=\"GET /v1/health\",code=\"200\"} 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("asbuilt_http_requests_total{route=\"unmatched\",code=\"404\"} 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("asbuilt_http_requests_total{route=\"POST /asbuilt.v1.HealthService/Check\",code=\"200\"} 1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("asbuilt_http_requests_in_flight 1\n"), std::string::npos) << text;  // this request
}

// --- start, stop, bind errors, TLS options ------------------------------

TEST_F(GatewayTest, BindFailureIsFailedPreconditionNamingTheAddress) {
  Start();
  GatewayOptions same = backend_.Options();
  same.port = gateway_->port();
  Result<std::unique_ptr<Gateway>> second = Gateway::Start(std::move(same));
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(second.error().message.find("127.0.0.1:" + std::to_string(gateway_->port())), std::string::npos)
      << second.error().message;
  GatewayOptions foreign = backend_.Options();
  foreign.host = "203.0.113.7";  // TEST-NET-3: never an address of this machine
  Result<std::unique_ptr<Gateway>> not_local = Gateway::Start(std::move(foreign));
  ASSERT_FALSE(not_local.ok());
  EXPECT_EQ(not_local.error().code, ErrorCode::kFailedPrecondition);
}

TEST_F(GatewayTest, BadOptionsAreTypedErrors) {
  GatewayOptions no_channel = backend_.Options();
  no_channel.channel = nullptr;
  EXPECT_EQ(Gateway::Start(no_channel).error().code, ErrorCode::kInvalidArgument);
  GatewayOptions half_tls = backend_.Options();
  half_tls.tls_cert = "/tmp/cert.pem";
  EXPECT_EQ(Gateway::Start(half_tls).error().code, ErrorCode::kInvalidArgument);
  GatewayOptions bad_port = backend_.Options();
  bad_port.port = 70000;
  EXPECT_EQ(Gateway::Start(bad_port).error().code, ErrorCode::kInvalidArgument);
  GatewayOptions no_threads = backend_.Options();
  no_threads.threads = 0;
  EXPECT_EQ(Gateway::Start(no_threads).error().code, ErrorCode::kInvalidArgument);
  GatewayOptions missing_dir = backend_.Options();
  missing_dir.static_dir = "/nonexistent/asbuilt/dashboard";
  Result<std::unique_ptr<Gateway>> missing = Gateway::Start(missing_dir);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("/nonexistent/asbuilt/dashboard"), std::string::npos);
  asbuilt::testing::TempDir temp;
  GatewayOptions unreadable_tls = backend_.Options();
  unreadable_tls.tls_cert = temp.File("missing-cert.pem");
  unreadable_tls.tls_key = temp.File("missing-key.pem");
  Result<std::unique_ptr<Gateway>> tls = Gateway::Start(unreadable_tls);
  ASSERT_FALSE(tls.ok());
  EXPECT_EQ(tls.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(tls.error().message.find("missing-cert.pem"), std::string::npos);
}

TEST_F(GatewayTest, StopIsIdempotentAndClosesThePort) {
  Start();
  const int port = gateway_->port();
  ASSERT_EQ(Client().Get("/healthz")->status, 200);
  gateway_->Stop();
  gateway_->Stop();
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(std::chrono::seconds(2));
  EXPECT_FALSE(client.Get("/healthz"));
}

}  // namespace
}  // namespace asbuilt::gateway
