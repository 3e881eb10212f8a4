#include "core/io/cloud_io.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

PointCloud Georeferenced() {
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  PointCloud cloud(origin);
  for (int i = 0; i < 50; ++i) {
    cloud.AddGlobal(origin + Eigen::Vector3d(0.0123 * i, -0.0456 * i, 0.001 * (i % 7)));
  }
  cloud.intensity().assign(cloud.size(), 100.0f);
  return cloud;
}

TEST(CloudIo, EveryFormatRoundTripsGeoreferencedMillimetres) {
  testing::TempDir dir;
  const PointCloud cloud = Georeferenced();
  for (const char* name : {"a.ply", "a.pcd", "a.las", "a.xyz", "a.csv", "a.pts"}) {
    const std::string path = dir.File(name);
    ASSERT_TRUE(WritePointCloud(path, cloud).ok()) << name;
    auto fmt = DetectCloudFormat(path);
    ASSERT_TRUE(fmt.ok());
    EXPECT_EQ(*fmt, CloudFormatFromExtension(path)) << name;
    auto back = ReadPointCloud(path);
    ASSERT_TRUE(back.ok()) << name << ": " << back.error().ToString();
    ASSERT_EQ(back->cloud.size(), cloud.size()) << name;
    for (size_t i = 0; i < cloud.size(); ++i) {
      ASSERT_LT((back->cloud.GlobalPosition(i) - cloud.GlobalPosition(i)).cwiseAbs().maxCoeff(), 1e-3)
          << name << " point " << i;
    }
  }
}

TEST(CloudIo, DetectionIgnoresMisleadingExtensions) {
  testing::TempDir dir;
  const PointCloud cloud = Georeferenced();
  ASSERT_TRUE(WritePointCloud(dir.File("real.las"), cloud).ok());
  std::filesystem::copy_file(dir.File("real.las"), dir.File("named.ply"));
  auto fmt = DetectCloudFormat(dir.File("named.ply"));
  ASSERT_TRUE(fmt.ok());
  EXPECT_EQ(*fmt, CloudFormat::kLas);
  EXPECT_TRUE(ReadPointCloud(dir.File("named.ply")).ok());
}

TEST(CloudIo, LazAndE57AreRefusedWithAClearMessage) {
  testing::TempDir dir;
  testing::WriteFile(dir.File("scan.e57"), std::string("ASTM-E57") + std::string(1016, '\0'));
  auto e57 = ReadPointCloud(dir.File("scan.e57"));
  ASSERT_FALSE(e57.ok());
  EXPECT_EQ(e57.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_NE(e57.error().message.find("E57"), std::string::npos);
  EXPECT_NE(e57.error().message.find("scan.e57"), std::string::npos);

  // A LAS header whose point format has the LASzip compression bit set.
  ASSERT_TRUE(WritePointCloud(dir.File("plain.las"), Georeferenced()).ok());
  std::string bytes = testing::ReadFile(dir.File("plain.las"));
  bytes[104] = static_cast<char>(static_cast<uint8_t>(bytes[104]) | 0x80);
  testing::WriteFile(dir.File("scan.laz"), bytes);
  auto laz = ReadPointCloud(dir.File("scan.laz"));
  ASSERT_FALSE(laz.ok());
  EXPECT_EQ(laz.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_NE(laz.error().message.find("LAZ"), std::string::npos);

  EXPECT_FALSE(WritePointCloud(dir.File("out.laz"), Georeferenced()).ok());
  EXPECT_FALSE(WritePointCloud(dir.File("out.e57"), Georeferenced()).ok());
}

TEST(CloudIo, UnknownEmptyAndMissingFiles) {
  testing::TempDir dir;
  testing::WriteFile(dir.File("blob.bin"), std::string("\x01\x02\x03\xff\xfe", 5));
  auto unknown = ReadPointCloud(dir.File("blob.bin"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_NE(unknown.error().message.find("blob.bin"), std::string::npos);

  testing::WriteFile(dir.File("empty.ply"), "");
  auto empty = ReadPointCloud(dir.File("empty.ply"));
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidData);

  auto missing = ReadPointCloud(dir.File("nope.ply"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);

  EXPECT_EQ(WritePointCloud(dir.File("out.foo"), Georeferenced()).error().code,
            ErrorCode::kInvalidArgument);
}

TEST(CloudIo, RealFilesFromOutsideReadThroughDetection) {
  ASBUILT_REQUIRE_REAL_DATA(folder, "pcl-test-clouds");
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".pcd") continue;
    ++files;
    auto r = ReadPointCloud(entry.path().string());
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_GT(r->cloud.size(), 100u) << entry.path();
    EXPECT_TRUE(r->cloud.Validate().ok()) << entry.path();
  }
  EXPECT_GE(files, 5u);
}

}  // namespace
}  // namespace asbuilt::io
