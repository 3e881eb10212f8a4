// asbuilt-bench-server-load: N clients at once against a fresh asbuiltd on
// loopback, each uploading a generated cloud over the client stream,
// submitting a preprocess job and watching it to the end, while pollers time
// GetJob. Prints the aggregate upload rate, GetJob latency percentiles, the
// server's peak memory and any errors.
//
//   asbuilt-bench-server-load [--clients 50] [--points 200000] [--jobs 2] [--asbuiltd PATH]
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <thread>

#include "tests/server/daemon_process.h"
#include "tests/server/load_driver.h"
#include "tests/server/room_cloud.h"

namespace {

namespace fs = std::filesystem;

fs::path Beside(const char* argv0, const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  return (ec ? fs::path(argv0) : self).parent_path() / name;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"asbuilt-bench-server-load: many clients uploading and watching at once"};
  int clients = 50;
  size_t points = 200'000;
  int jobs = 2;
  std::string asbuiltd = Beside(argv[0], "asbuiltd").string();
  app.add_option("--clients", clients, "clients at once")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--points", points, "points per uploaded cloud (12 B each in PLY)")->capture_default_str();
  app.add_option("--jobs", jobs, "the server's concurrent jobs")->capture_default_str();
  app.add_option("--asbuiltd", asbuiltd, "server binary")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const fs::path dir = fs::temp_directory_path() / fmt::format("asbuilt-load-{}", ::getpid());
  fs::create_directories(dir);
  asbuilt::testing::LoadOptions options;
  options.clients = clients;
  for (int i = 0; i < 4; ++i) {
    const std::string file = (dir / fmt::format("room{}.ply", i)).string();
    if (!asbuilt::testing::WriteRoomCloud(file, points + 100 * static_cast<size_t>(i))) {
      fmt::print(stderr, "cannot write {}\n", file);
      return 1;
    }
    options.files.push_back(file);
  }
  asbuilt::testing::DaemonProcess server(asbuiltd,
                                         {"--listen", "127.0.0.1:0", "--http-listen", "off", "--data-dir",
                                          (dir / "data").string(), "--jobs", std::to_string(jobs), "--log-level",
                                          "warn"},
                                         (dir / "asbuiltd.log").string());
  const auto line = server.ReadLine(std::chrono::seconds(30));
  std::smatch match;
  const std::string text = line.value_or("");
  if (!server.started() || !std::regex_match(text, match, std::regex(R"(listening on (\S+))"))) {
    fmt::print(stderr, "asbuiltd did not start: {}\n{}\n", text, server.Stderr());
    return 1;
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(8 << 20);
  auto channel = grpc::CreateCustomChannel(match[1].str(), grpc::InsecureChannelCredentials(), args);
  const auto result = asbuilt::testing::RunLoad(channel, options);
  const uint64_t peak = asbuilt::testing::PeakRssBytes(server.pid());
  server.Signal(SIGTERM);
  server.Wait(std::chrono::seconds(60));

  fmt::print("clients {}, {} points ({:.1f} MB) per upload, server --jobs {}, {} hardware threads\n", clients, points,
             static_cast<double>(result.bytes_uploaded) / std::max(1, result.uploads_ok) / 1e6, jobs,
             std::thread::hardware_concurrency());
  fmt::print("uploads ok {}/{}, jobs succeeded {}/{}, errors {}\n", result.uploads_ok, clients, result.jobs_succeeded,
             clients, result.errors.size());
  fmt::print("upload: {:.1f} MB in {:.2f} s = {:.1f} MB/s aggregate\n", result.bytes_uploaded / 1e6,
             result.upload_seconds, result.bytes_uploaded / 1e6 / std::max(result.upload_seconds, 1e-9));
  fmt::print("GetJob under load: {} calls, p50 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
             result.get_job_seconds.size(), result.Percentile(0.5) * 1e3, result.Percentile(0.99) * 1e3,
             result.Percentile(1.0) * 1e3);
  fmt::print("whole run {:.1f} s; asbuiltd peak RSS {} MiB\n", result.total_seconds, peak >> 20);
  for (const auto& e : result.errors) fmt::print("error: {}\n", e);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return result.errors.empty() ? 0 : 1;
}
