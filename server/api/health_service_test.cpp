#include "server/api/health_service.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <memory>
#include <regex>

#include "server/api/version.h"

namespace asbuilt::api {
namespace {

using namespace std::chrono_literals;

// A fake pair of clocks the test moves by hand.
struct FakeClocks {
  std::chrono::system_clock::time_point wall{std::chrono::seconds(1'700'000'000) + 250ms};
  std::chrono::steady_clock::time_point steady{std::chrono::hours(5)};

  HealthClocks Get() {
    return {[this] { return wall; }, [this] { return steady; }};
  }
};

// The service behind a real gRPC server, reached over an in-process channel.
class HealthServer {
 public:
  explicit HealthServer(HealthService* service) {
    grpc::ServerBuilder builder;
    builder.RegisterService(service);
    server_ = builder.BuildAndStart();
    stub_ = v1::HealthService::NewStub(server_->InProcessChannel(grpc::ChannelArguments()));
  }
  ~HealthServer() { server_->Shutdown(); }

  v1::HealthCheckResponse Check() {
    grpc::ClientContext context;
    v1::HealthCheckResponse response;
    const grpc::Status status = stub_->Check(&context, v1::HealthCheckRequest(), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

 private:
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<v1::HealthService::Stub> stub_;
};

TEST(HealthService, ReportsVersionStartTimeUptimeAndQueue) {
  FakeClocks clocks;
  QueueCounts counts{3, 1};
  HealthService service("1.2.3", [&] { return counts; }, clocks.Get());
  HealthServer server(&service);

  clocks.steady += 90s + 500ms;
  clocks.wall += 1h;  // a wall-clock jump must not change the uptime
  const v1::HealthCheckResponse first = server.Check();
  EXPECT_EQ(first.status(), v1::SERVING_STATUS_SERVING);
  EXPECT_EQ(first.version(), "1.2.3");
  EXPECT_EQ(first.start_time().seconds(), 1'700'000'000);
  EXPECT_EQ(first.start_time().nanos(), 250'000'000);
  EXPECT_EQ(first.uptime().seconds(), 90);
  EXPECT_EQ(first.uptime().nanos(), 500'000'000);
  EXPECT_EQ(first.queued_jobs(), 3u);
  EXPECT_EQ(first.running_jobs(), 1u);

  // The queue is asked on every call, not cached.
  counts = {0, 2};
  clocks.steady += 10s;
  const v1::HealthCheckResponse second = server.Check();
  EXPECT_EQ(second.uptime().seconds(), 100);
  EXPECT_EQ(second.queued_jobs(), 0u);
  EXPECT_EQ(second.running_jobs(), 2u);
  EXPECT_EQ(second.start_time().seconds(), first.start_time().seconds());
}

TEST(HealthService, NotServingWhileShuttingDown) {
  HealthService service("0.0.1", [] { return QueueCounts{}; });
  HealthServer server(&service);
  EXPECT_EQ(server.Check().status(), v1::SERVING_STATUS_SERVING);
  service.SetServing(false);
  EXPECT_EQ(server.Check().status(), v1::SERVING_STATUS_NOT_SERVING);
  service.SetServing(true);
  EXPECT_EQ(server.Check().status(), v1::SERVING_STATUS_SERVING);
}

TEST(HealthService, RealClocksGiveAnUptimeThatNeverDecreases) {
  HealthService service("0.0.1", nullptr);  // no queue yet: zero counts
  HealthServer server(&service);
  const v1::HealthCheckResponse first = server.Check();
  const v1::HealthCheckResponse second = server.Check();
  const auto nanos = [](const google::protobuf::Duration& d) {
    return d.seconds() * 1'000'000'000LL + d.nanos();
  };
  EXPECT_GE(nanos(first.uptime()), 0);
  EXPECT_GE(nanos(second.uptime()), nanos(first.uptime()));
  EXPECT_EQ(second.queued_jobs(), 0u);
  EXPECT_GT(first.start_time().seconds(), 1'600'000'000);  // a real wall clock (after 2020)
}

TEST(ServerVersion, IsTheProjectsSemanticVersion) {
  const std::string version(ServerVersion());
  EXPECT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+)"))) << version;
}

}  // namespace
}  // namespace asbuilt::api
