// 50 clients uploading and watching at once against the real asbuiltd: no
// call fails and the server's memory stays bounded. Throughput and GetJob
// latency are reported as test properties (and measured properly by
// asbuilt-bench-server-load; tests never assert time).
#include <gtest/gtest.h>

#include "tests/server/load_driver.h"
#include "tests/server/running_server.h"
#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

TEST(ServerLoad, FiftyClientsUploadAndWatchAtOnceWithoutErrorsInBoundedMemory) {
  TempDir dir;
  RunningServer server(dir.File("data"), dir.File("asbuiltd.log"), {"--jobs", "2"});
  ASSERT_TRUE(server.Start());
  LoadOptions options;
  options.clients = 50;
  for (int i = 0; i < 5; ++i) {
    const std::string file = dir.File("room" + std::to_string(i) + ".ply");
    WriteRoomPly(file, 20'000 + 1000 * static_cast<size_t>(i));
    options.files.push_back(file);
  }
  const LoadResult result = RunLoad(server.channel(), options);
  for (const auto& e : result.errors) ADD_FAILURE() << e;
  EXPECT_EQ(result.uploads_ok, 50);
  EXPECT_EQ(result.jobs_succeeded, 50);
  EXPECT_GT(result.get_job_seconds.size(), 0u);
  const uint64_t peak = PeakRssBytes(server.pid());
  EXPECT_GT(peak, 0u);
  EXPECT_LT(peak, uint64_t{1} << 30) << "asbuiltd peaked at " << peak / (1 << 20) << " MiB";
  ::testing::Test::RecordProperty("upload_mb_per_s",
                                  std::to_string(result.bytes_uploaded / 1e6 / std::max(result.upload_seconds, 1e-9)));
  ::testing::Test::RecordProperty("get_job_p99_ms", std::to_string(result.Percentile(0.99) * 1e3));
  ::testing::Test::RecordProperty("peak_rss_mib", std::to_string(peak >> 20));
  EXPECT_EQ(server.Stop(), std::optional<int>(0));
}

}  // namespace
}  // namespace asbuilt::testing
