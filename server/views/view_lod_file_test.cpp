#include "server/views/view_lod_file.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/io/base/endian.h"

namespace asbuilt::views {
namespace {

// A georeferenced 60 x 60 floor with every channel a view carries.
PointCloud ColouredFloor() {
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  PointCloud cloud(origin);
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) cloud.AddGlobal(origin + Eigen::Vector3d(0.05 * i, 0.05 * j, 0.001 * i));
  }
  const size_t n = cloud.size();
  cloud.colors().resize(n);
  cloud.intensity().resize(n);
  cloud.labels().resize(n);
  cloud.object_ids().resize(n);
  for (size_t i = 0; i < n; ++i) {
    cloud.colors()[i] = Rgb16{static_cast<uint16_t>((i % 256) * 257), 0, static_cast<uint16_t>(65535 - (i % 256) * 257)};
    cloud.intensity()[i] = static_cast<float>(i % 100) / 99.0f;
    cloud.labels()[i] = static_cast<int32_t>(i % 9);
    cloud.object_ids()[i] = static_cast<int32_t>(i / 100) - 1;
  }
  return cloud;
}

std::string WriteToString(const PointCloud& cloud, const ViewLod& lod) {
  std::string bytes;
  const Status st = WriteViewLodFile(cloud, lod, [&bytes](const void* data, size_t n) {
    bytes.append(static_cast<const char*>(data), n);
    return Status::Ok();
  });
  EXPECT_TRUE(st.ok());
  return bytes;
}

ReadAt ReaderOf(const std::string& bytes) {
  return [&bytes](uint64_t offset, void* buffer, size_t n) -> Result<size_t> {
    if (offset >= bytes.size()) return size_t{0};
    const size_t got = std::min<size_t>(n, bytes.size() - offset);
    std::memcpy(buffer, bytes.data() + offset, got);
    return got;
  };
}

class ViewLodFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto lod = BuildViewLod(cloud_);
    ASSERT_TRUE(lod.ok()) << lod.error().ToString();
    lod_ = std::move(*lod);
    bytes_ = WriteToString(cloud_, lod_);
  }
  PointCloud cloud_ = ColouredFloor();
  ViewLod lod_;
  std::string bytes_;
};

TEST_F(ViewLodFileTest, HeaderRoundTrips) {
  auto header = ReadViewLodHeader(ReaderOf(bytes_), bytes_.size(), "test view");
  ASSERT_TRUE(header.ok()) << header.error().ToString();
  EXPECT_EQ(header->point_count, cloud_.size());
  EXPECT_EQ(header->origin, cloud_.origin());
  EXPECT_EQ(header->bounds.min, lod_.bounds.min);
  EXPECT_EQ(header->bounds.max, lod_.bounds.max);
  EXPECT_EQ(header->level_count, lod_.level_count);
  EXPECT_TRUE(header->channels.rgb && header->channels.intensity && header->channels.label && header->channels.object_id);
  ASSERT_EQ(header->tiles.size(), lod_.tiles.size());
  for (size_t t = 0; t < lod_.tiles.size(); ++t) {
    EXPECT_EQ(header->tiles[t].first, lod_.tiles[t].first);
    EXPECT_EQ(header->tiles[t].count, lod_.tiles[t].count);
    EXPECT_EQ(header->tiles[t].parent, lod_.tiles[t].parent);
  }
  EXPECT_EQ(header->file_size, bytes_.size());
}

TEST_F(ViewLodFileTest, TilePartsCarryEachPointsChannels) {
  auto header = ReadViewLodHeader(ReaderOf(bytes_), bytes_.size(), "test view");
  ASSERT_TRUE(header.ok());
  const uint32_t tile = static_cast<uint32_t>(header->tiles.size() - 1);
  const ViewTileRange& range = header->tiles[tile];
  ASSERT_GE(range.count, 2u);
  auto part = ReadViewTilePart(ReaderOf(bytes_), *header, tile, 1, range.count - 1, "test view");
  ASSERT_TRUE(part.ok()) << part.error().ToString();
  ASSERT_EQ(part->positions.size(), 12u * (range.count - 1));
  for (uint32_t k = 0; k < part->count; ++k) {
    const uint32_t i = lod_.order[range.first + 1 + k];
    const auto* p = reinterpret_cast<const uint8_t*>(part->positions.data()) + 12 * k;
    // Offsets from the origin: the global position comes back to well under 1 mm.
    const Eigen::Vector3d global = header->origin + Eigen::Vector3d(io::LoadLE<float>(p), io::LoadLE<float>(p + 4),
                                                                   io::LoadLE<float>(p + 8));
    EXPECT_LT((global - cloud_.GlobalPosition(i)).norm(), 1e-5);
    EXPECT_EQ(static_cast<uint8_t>(part->rgb[3 * k]), cloud_.colors()[i].r >> 8);
    EXPECT_EQ(static_cast<uint8_t>(part->rgb[3 * k + 2]), cloud_.colors()[i].b >> 8);
    const auto* q = reinterpret_cast<const uint8_t*>(part->intensity.data()) + 2 * k;
    EXPECT_NEAR(io::LoadLE<uint16_t>(q) / 65535.0, cloud_.intensity()[i], 1e-4);
    EXPECT_EQ(io::LoadLE<int32_t>(reinterpret_cast<const uint8_t*>(part->labels.data()) + 4 * k), cloud_.labels()[i]);
    EXPECT_EQ(io::LoadLE<int32_t>(reinterpret_cast<const uint8_t*>(part->object_ids.data()) + 4 * k),
              cloud_.object_ids()[i]);
  }
}

TEST_F(ViewLodFileTest, TileRangesOutsideTheViewAreRefused) {
  auto header = ReadViewLodHeader(ReaderOf(bytes_), bytes_.size(), "test view");
  ASSERT_TRUE(header.ok());
  const auto tiles = static_cast<uint32_t>(header->tiles.size());
  auto unknown = ReadViewTilePart(ReaderOf(bytes_), *header, tiles, 0, 1, "test view");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kInvalidArgument);
  auto past = ReadViewTilePart(ReaderOf(bytes_), *header, 0, header->tiles[0].count, 1, "test view");
  ASSERT_FALSE(past.ok());
  EXPECT_EQ(past.error().code, ErrorCode::kInvalidArgument);
}

TEST_F(ViewLodFileTest, TruncatedFileNamesTheByteOffset) {
  const std::string cut = bytes_.substr(0, bytes_.size() - 7);
  auto header = ReadViewLodHeader(ReaderOf(cut), cut.size(), "cached view k");
  ASSERT_FALSE(header.ok());
  EXPECT_EQ(header.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(header.error().message.find("cached view k: byte "), std::string::npos) << header.error().message;
  const std::string tiny = bytes_.substr(0, 20);
  auto short_header = ReadViewLodHeader(ReaderOf(tiny), tiny.size(), "cached view k");
  ASSERT_FALSE(short_header.ok());
  EXPECT_NE(short_header.error().message.find("truncated"), std::string::npos) << short_header.error().message;
}

TEST_F(ViewLodFileTest, ForeignOrCorruptFilesAreRefused) {
  std::string foreign = bytes_;
  foreign[0] = 'X';
  auto a = ReadViewLodHeader(ReaderOf(foreign), foreign.size(), "v");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("byte 0: not a view file"), std::string::npos) << a.error().message;
  // A tile whose count no longer continues the table (first tile's count + 1).
  std::string corrupt = bytes_;
  const size_t first_tile_count = 8 + 4 + 4 + 8 + 4 + 4 + 8 * 14 + 20;
  uint32_t count = io::LoadLE<uint32_t>(reinterpret_cast<const uint8_t*>(corrupt.data()) + first_tile_count);
  io::StoreLE<uint32_t>(reinterpret_cast<uint8_t*>(corrupt.data()) + first_tile_count, count + 1);
  auto b = ReadViewLodHeader(ReaderOf(corrupt), corrupt.size(), "v");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kInvalidData);
}

TEST(ViewLodFile, CloudWithoutChannelsHasPositionsOnly) {
  PointCloud cloud(Eigen::Vector3d::Zero());
  for (int i = 0; i < 100; ++i) cloud.AddGlobal(Eigen::Vector3d(0.1 * i, 0.0, 0.0));
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok());
  const std::string bytes = WriteToString(cloud, *lod);
  auto header = ReadViewLodHeader(ReaderOf(bytes), bytes.size(), "v");
  ASSERT_TRUE(header.ok()) << header.error().ToString();
  EXPECT_FALSE(header->channels.rgb || header->channels.intensity || header->channels.label ||
               header->channels.object_id);
  auto part = ReadViewTilePart(ReaderOf(bytes), *header, 0, 0, header->tiles[0].count, "v");
  ASSERT_TRUE(part.ok());
  EXPECT_TRUE(part->rgb.empty() && part->labels.empty());
  EXPECT_EQ(bytes.size(), header->positions_at + 12 * 100);
}

}  // namespace
}  // namespace asbuilt::views
