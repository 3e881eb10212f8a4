// asbuiltd as a user runs it: started on an ephemeral loopback port, asked
// for its health by a real gRPC client, stopped by a signal; and refused
// flags, busy ports and unusable data directories.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "asbuilt/v1/health.grpc.pb.h"
#include "server/api/version.h"
#include "tests/server/daemon_process.h"
#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Generous bounds so a loaded CI machine never fails a test; a hung server
// fails it instead of hanging the run.
constexpr auto kStartTimeout = 30s;
constexpr auto kExitTimeout = 30s;

class Asbuiltd : public ::testing::Test {
 protected:
  std::unique_ptr<DaemonProcess> Start(const std::vector<std::string>& args,
                                       const std::vector<std::string>& env = {}) {
    auto process = std::make_unique<DaemonProcess>(ASBUILTD_PATH, args, dir_.File("stderr.log"), env);
    EXPECT_TRUE(process->started()) << process->start_error();
    return process;
  }

  // Starts a server on 127.0.0.1:0 and returns the port it prints.
  std::unique_ptr<DaemonProcess> StartServing(int* port, std::vector<std::string> args = {}) {
    args.insert(args.begin(), {"--listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:0", "--data-dir", data_dir()});
    std::unique_ptr<DaemonProcess> process = Start(args);
    const std::optional<std::string> line = process->ReadLine(kStartTimeout);
    EXPECT_TRUE(line.has_value()) << "no 'listening on' line; stderr:\n" << process->Stderr();
    std::smatch match;
    const std::string text = line.value_or("");
    EXPECT_TRUE(std::regex_match(text, match, std::regex(R"(listening on 127\.0\.0\.1:(\d+))"))) << text;
    *port = match.empty() ? 0 : std::stoi(match[1].str());
    const std::optional<std::string> http_line = process->ReadLine(kStartTimeout);
    std::smatch http_match;
    const std::string http_text = http_line.value_or("");
    EXPECT_TRUE(std::regex_match(http_text, http_match, std::regex(R"(http listening on 127\.0\.0\.1:(\d+))")))
        << http_text << "\nstderr:\n" << process->Stderr();
    http_port_ = http_match.empty() ? 0 : std::stoi(http_match[1].str());
    return process;
  }

  // Runs asbuiltd to completion; returns its exit code.
  int RunToExit(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    std::unique_ptr<DaemonProcess> process = Start(args, env);
    const std::optional<int> code = process->Wait(kExitTimeout);
    EXPECT_TRUE(code.has_value()) << "asbuiltd did not exit; stderr:\n" << process->Stderr();
    stdout_ = process->ReadRest();
    stderr_ = process->Stderr();
    return code.value_or(-1);
  }

  std::string data_dir() const { return dir_.File("data"); }

  TempDir dir_;
  int http_port_ = 0;  // of the last StartServing
  std::string stdout_;
  std::string stderr_;
};

grpc::Status CheckHealth(int port, v1::HealthCheckResponse* response) {
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials());
  auto stub = v1::HealthService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kStartTimeout);
  return stub->Check(&context, v1::HealthCheckRequest(), response);
}

int64_t Nanos(const google::protobuf::Duration& d) { return d.seconds() * 1'000'000'000LL + d.nanos(); }

TEST_F(Asbuiltd, ServesHealthOverLoopbackAndStopsCleanlyOnSigterm) {
  int port = 0;
  std::unique_ptr<DaemonProcess> server = StartServing(&port);
  ASSERT_GT(port, 0);
  EXPECT_TRUE(fs::is_directory(data_dir()));
  EXPECT_EQ(fs::status(data_dir()).permissions() & fs::perms::all, fs::perms::owner_all);

  v1::HealthCheckResponse first;
  const grpc::Status status = CheckHealth(port, &first);
  ASSERT_TRUE(status.ok()) << status.error_code() << " " << status.error_message();
  EXPECT_EQ(first.status(), v1::SERVING_STATUS_SERVING);
  EXPECT_EQ(first.version(), api::ServerVersion());
  EXPECT_EQ(first.queued_jobs(), 0u);
  EXPECT_EQ(first.running_jobs(), 0u);
  EXPECT_GT(first.start_time().seconds(), 0);

  v1::HealthCheckResponse second;
  ASSERT_TRUE(CheckHealth(port, &second).ok());
  EXPECT_GE(Nanos(second.uptime()), Nanos(first.uptime()));
  EXPECT_EQ(second.start_time().seconds(), first.start_time().seconds());

  server->Signal(SIGTERM);
  const std::optional<int> code = server->Wait(kExitTimeout);
  ASSERT_TRUE(code.has_value()) << "no exit after SIGTERM; stderr:\n" << server->Stderr();
  EXPECT_EQ(*code, 0) << server->Stderr();
  EXPECT_NE(server->Stderr().find("shutting down"), std::string::npos) << server->Stderr();
  // After the stop nothing answers on the port any more.
  v1::HealthCheckResponse after;
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 2s);
  EXPECT_EQ(v1::HealthService::NewStub(channel)->Check(&context, v1::HealthCheckRequest(), &after).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(Asbuiltd, StopsCleanlyOnSigint) {
  int port = 0;
  std::unique_ptr<DaemonProcess> server = StartServing(&port);
  v1::HealthCheckResponse response;
  ASSERT_TRUE(CheckHealth(port, &response).ok());
  server->Signal(SIGINT);
  const std::optional<int> code = server->Wait(kExitTimeout);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << server->Stderr();
}

TEST_F(Asbuiltd, UnparsableListenAddressIsAUsageErrorWithExitCode2) {
  const struct {
    const char* listen;
    const char* reason;
  } cases[] = {
      {"nonsense", "missing port"},
      {"127.0.0.1:99999", "port out of range"},
      {"127.0.0.1:http", "port is not a number"},
      {"[::1:5", "'[' without ']'"},
      {"999.1.1.1:5", "not an IPv4 address or host name"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.listen);
    EXPECT_EQ(RunToExit({"--listen", c.listen, "--data-dir", data_dir()}), 2);
    EXPECT_NE(stderr_.find(std::string("--listen '") + c.listen + "'"), std::string::npos) << stderr_;
    EXPECT_NE(stderr_.find(c.reason), std::string::npos) << stderr_;
    EXPECT_EQ(stdout_, "");  // no "listening on" line
  }
}

TEST_F(Asbuiltd, BadFlagsAreUsageErrorsWithExitCode2) {
  EXPECT_EQ(RunToExit({"--frobnicate"}), 2);
  EXPECT_NE(stderr_.find("frobnicate"), std::string::npos) << stderr_;
  EXPECT_EQ(RunToExit({"--jobs", "0", "--data-dir", data_dir()}), 2);
  EXPECT_NE(stderr_.find("--jobs"), std::string::npos) << stderr_;
  EXPECT_EQ(RunToExit({"--threads-per-job", "-1", "--data-dir", data_dir()}), 2);
  EXPECT_EQ(RunToExit({"--log-level", "loud", "--data-dir", data_dir()}), 2);
  EXPECT_FALSE(fs::exists(data_dir()));  // nothing is created before the flags are valid
}

TEST_F(Asbuiltd, VersionAndHelpExitWith0) {
  EXPECT_EQ(RunToExit({"--version"}), 0);
  EXPECT_EQ(stdout_, std::string(api::ServerVersion()) + "\n");
  EXPECT_EQ(RunToExit({"--help"}), 0);
  EXPECT_NE(stdout_.find("--listen"), std::string::npos);
  EXPECT_NE(stdout_.find("--data-dir"), std::string::npos);
}

TEST_F(Asbuiltd, SecondServerOnABusyPortFailsToStartWithExitCode1) {
  int port = 0;
  std::unique_ptr<DaemonProcess> first = StartServing(&port);
  ASSERT_GT(port, 0);
  const std::string listen = "127.0.0.1:" + std::to_string(port);
  EXPECT_EQ(RunToExit({"--listen", listen, "--data-dir", dir_.File("other")}), 1);
  EXPECT_NE(stderr_.find("cannot listen on " + listen), std::string::npos) << stderr_;
  // The first server is unharmed.
  v1::HealthCheckResponse response;
  EXPECT_TRUE(CheckHealth(port, &response).ok());
  first->Signal(SIGTERM);
  EXPECT_EQ(first->Wait(kExitTimeout), std::optional<int>(0));
}

TEST_F(Asbuiltd, DataDirThatIsAFileFailsToStartWithExitCode1) {
  WriteFile(dir_.File("not-a-dir"), "x");
  EXPECT_EQ(RunToExit({"--listen", "127.0.0.1:0", "--data-dir", dir_.File("not-a-dir")}), 1);
  EXPECT_NE(stderr_.find("--data-dir " + dir_.File("not-a-dir")), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("not a directory"), std::string::npos) << stderr_;

  EXPECT_EQ(RunToExit({"--listen", "127.0.0.1:0", "--data-dir", dir_.File("not-a-dir") + "/below"}), 1);
  EXPECT_NE(stderr_.find("cannot create directory"), std::string::npos) << stderr_;
}

TEST_F(Asbuiltd, SecondServerOnTheSameDataDirIsRefused) {
  const std::string data = dir_.File("shared-data");
  std::unique_ptr<DaemonProcess> first = Start({"--listen", "127.0.0.1:0", "--http-listen", "off", "--data-dir", data});
  ASSERT_TRUE(first->ReadLine(kStartTimeout).has_value()) << first->Stderr();
  EXPECT_EQ(RunToExit({"--listen", "127.0.0.1:0", "--http-listen", "off", "--data-dir", data}), 1);
  EXPECT_NE(stderr_.find("in use by another server"), std::string::npos) << stderr_;
  EXPECT_TRUE(fs::exists(fs::path(data) / "db"));  // the first one's store is there
  first->Signal(SIGTERM);
  EXPECT_EQ(first->Wait(kExitTimeout), std::optional<int>(0));
}

TEST_F(Asbuiltd, DefaultDataDirFollowsXdgDataHome) {
  const std::string xdg = dir_.File("xdg");
  std::unique_ptr<DaemonProcess> server = Start({"--listen", "127.0.0.1:0", "--http-listen", "off"}, {"XDG_DATA_HOME=" + xdg});
  const std::optional<std::string> line = server->ReadLine(kStartTimeout);
  ASSERT_TRUE(line.has_value()) << server->Stderr();
  EXPECT_TRUE(fs::is_directory(fs::path(xdg) / "asbuilt"));
  EXPECT_NE(server->Stderr().find("data " + xdg + "/asbuilt"), std::string::npos) << server->Stderr();
  server->Signal(SIGTERM);
  EXPECT_EQ(server->Wait(kExitTimeout), std::optional<int>(0));

  // Without XDG_DATA_HOME (or with a relative one, which XDG says to ignore) it is under HOME.
  const std::string home = dir_.File("home");
  server = Start({"--listen", "127.0.0.1:0", "--http-listen", "off"}, {"XDG_DATA_HOME=relative/dir", "HOME=" + home});
  ASSERT_TRUE(server->ReadLine(kStartTimeout).has_value()) << server->Stderr();
  EXPECT_TRUE(fs::is_directory(fs::path(home) / ".local/share/asbuilt"));
  server->Signal(SIGTERM);
  EXPECT_EQ(server->Wait(kExitTimeout), std::optional<int>(0));
}

}  // namespace
}  // namespace asbuilt::testing
