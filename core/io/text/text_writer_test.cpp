#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/io/text/text_format.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::ReadFile;
using asbuilt::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// A UTM cloud whose origin is the one the reader picks (the first point
// rounded to 100 m), so float offsets come back bit for bit. The first
// point sits 0.125 m (exact in float) east of the origin.
PointCloud MakeCloud(size_t n, bool all_channels) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40, 40);
  PointCloud cloud(Eigen::Vector3d(500000, 4000000, 0));
  for (size_t i = 0; i < n; ++i) {
    cloud.AddGlobal(Eigen::Vector3d(500000 + (i ? u(rng) : 0.125), 4000000 + u(rng), 50 + u(rng)));
  }
  if (!all_channels) return cloud;
  cloud.intensity().resize(n);
  cloud.colors().resize(n);
  cloud.normals().resize(n);
  cloud.labels().resize(n);
  cloud.object_ids().resize(n);
  cloud.curvature().resize(n);
  auto& dev = cloud.AddField("deviation", ScalarType::kFloat64);
  for (size_t i = 0; i < n; ++i) {
    cloud.intensity()[i] = static_cast<float>(u(rng));
    cloud.colors()[i] = {static_cast<uint16_t>(257 * (i % 256)), 0, static_cast<uint16_t>(257 * 255)};
    cloud.normals()[i] = Eigen::Vector3f(static_cast<float>(u(rng)), 1.0f / 3.0f, -0.1f).normalized();
    cloud.labels()[i] = static_cast<int32_t>(i % 40) - 1;
    cloud.object_ids()[i] = static_cast<int32_t>(i * 1000);
    cloud.curvature()[i] = static_cast<float>(1.0 / (i + 3));
    dev.Set(i, u(rng) / 3.0);
  }
  return cloud;
}

void ExpectIdentical(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.origin(), b.origin());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.GlobalPosition(i), b.GlobalPosition(i)) << i;
  }
  EXPECT_EQ(a.intensity(), b.intensity());
  EXPECT_EQ(a.colors(), b.colors());
  EXPECT_EQ(a.normals(), b.normals());
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.object_ids(), b.object_ids());
  EXPECT_EQ(a.curvature(), b.curvature());
  for (const auto& f : a.extra_fields()) {
    const ScalarField* g = b.FindField(f.name());
    ASSERT_NE(g, nullptr) << f.name();
    for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(g->Get(i), f.Get(i)) << f.name() << i;
  }
}

TEST(TextWriter, RoundTripsAreExactForEveryFlavour) {
  TempDir dir;
  for (const char* name : {"c.xyz", "c.csv", "c.txt", "c.asc"}) {
    const PointCloud cloud = MakeCloud(300, true);
    const std::string path = dir.File(name);
    ASSERT_TRUE(WriteText(path, cloud).ok()) << name;
    auto r = ReadText(path);
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    ExpectIdentical(cloud, r->cloud);
  }
}

TEST(TextWriter, CsvHasAHeaderAndCommas) {
  TempDir dir;
  const std::string path = dir.File("c.csv");
  ASSERT_TRUE(WriteText(path, MakeCloud(2, true)).ok());
  EXPECT_THAT(ReadFile(path),
              StartsWith("x,y,z,intensity,r,g,b,nx,ny,nz,label,object_id,curvature,deviation\n"
                         "500000.125,"));
}

TEST(TextWriter, PlainXyzHasNoHeaderWhenACountRuleFits) {
  TempDir dir;
  const std::string path = dir.File("c.xyz");
  PointCloud cloud = MakeCloud(2, false);
  cloud.intensity() = {1.5f, 2};
  ASSERT_TRUE(WriteText(path, cloud).ok());
  EXPECT_THAT(ReadFile(path), StartsWith("500000.125 "));
  auto r = ReadText(path);
  ASSERT_TRUE(r.ok());
  ExpectIdentical(cloud, r->cloud);
}

TEST(TextWriter, PtsHasTheCountAndLeicaOrder) {
  TempDir dir;
  const std::string path = dir.File("c.pts");
  PointCloud cloud = MakeCloud(3, false);
  cloud.intensity() = {-2048, 0, 2047};
  cloud.colors() = {{257, 514, 771}, {0, 0, 0}, {65535, 65535, 65535}};
  ASSERT_TRUE(WriteText(path, cloud).ok());
  const std::string text = ReadFile(path);
  EXPECT_THAT(text, StartsWith("3\n500000.125 "));
  EXPECT_THAT(text, HasSubstr(" -2048 1 2 3\n"));
  auto r = ReadText(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ExpectIdentical(cloud, r->cloud);
}

TEST(TextWriter, SixteenBitColoursAreWrittenAsStored) {
  TempDir dir;
  const std::string path = dir.File("c16.xyz");
  PointCloud cloud = MakeCloud(2, false);
  cloud.colors() = {{1000, 2, 65535}, {300, 0, 1}};
  ASSERT_TRUE(WriteText(path, cloud).ok());
  auto r = ReadText(path);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->cloud.colors(), cloud.colors());
}

TEST(TextWriter, ExplicitColumnsAndDelimiter) {
  TempDir dir;
  const std::string path = dir.File("c.dat");
  const PointCloud cloud = MakeCloud(4, true);
  WriteOptions options;
  options.text.columns = "x,y,z,deviation";
  options.text.delimiter = ';';
  ASSERT_TRUE(WriteText(path, cloud, options).ok());
  EXPECT_THAT(ReadFile(path), StartsWith("x;y;z;deviation\n"));
  auto r = ReadText(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.FindField("deviation")->Get(3), cloud.FindField("deviation")->Get(3));
  options.text.columns = "x,y,z,missing_field";
  const Status s = WriteText(path, cloud, options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(s.error().message, HasSubstr("missing_field"));
  options.text.columns = "x,y";
  EXPECT_FALSE(WriteText(path, cloud, options).ok());
}

TEST(TextWriter, RefusesEmptyCloudsAndCancels) {
  TempDir dir;
  const std::string path = dir.File("e.xyz");
  const Status s = WriteText(path, PointCloud());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  WriteOptions options;
  options.progress = Progress([](std::string_view, double) { return false; });
  const Status c = WriteText(path, MakeCloud(3, false), options);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kCancelled);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace asbuilt::io
