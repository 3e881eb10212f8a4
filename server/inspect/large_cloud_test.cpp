// The 10-million-point case the server must inspect in seconds. Disabled by
// default (it writes a 240 MB file and takes ~10 s on 2 cores); run it with
//   asbuilt_server_inspect_tests --gtest_also_run_disabled_tests --gtest_filter='*TenMillion*'
// It checks the result like any other test and logs the time (never asserts it).
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "asbuilt/v1/datasets.pb.h"
#include "core/io/cloud_io.h"
#include "server/inspect/dataset_inspector.h"
#include "server/inspect/inspect_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

TEST(LargeCloud, DISABLED_TenMillionPointGeoreferencedPly) {
  ::asbuilt::testing::TempDir dir;
  constexpr int kSide = 3163;  // 10 004 569 points
  const Eigen::Vector3d corner(500000.0, 4000000.0, 250.0);
  const PointCloud grid = testing::MakeGridCloud(kSide, 0.01, corner);
  const std::string path = dir.File("big.ply");
  ASSERT_TRUE(io::WritePointCloud(path, grid).ok());
  const auto start = std::chrono::steady_clock::now();
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  spdlog::info("inspected {} points ({} MB PLY) in {:.2f} s", m->point_cloud().point_count(),
               std::filesystem::file_size(path) >> 20, seconds);
  RecordProperty("inspect_seconds", std::to_string(seconds));
  EXPECT_EQ(m->point_cloud().point_count(), static_cast<uint64_t>(kSide) * kSide);
  EXPECT_TRUE(m->point_cloud().georeferenced());
  EXPECT_NEAR(m->point_cloud().bounds().min().x(), grid.GlobalBounds().min.x(), 1e-3);
  EXPECT_NEAR(m->point_cloud().bounds().max().y(), grid.GlobalBounds().max.y(), 1e-3);
  EXPECT_NEAR(m->point_cloud().mean_spacing(), 0.01, 0.2 * 0.01);  // measured on 200k of 10M points
}

}  // namespace
}  // namespace asbuilt::inspect
