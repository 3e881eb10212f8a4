#include "server/views/view_lod_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"

namespace asbuilt::views {
namespace {

constexpr char kMagic[8] = {'A', 'S', 'B', 'V', 'I', 'E', 'W', '1'};
constexpr uint32_t kVersion = 1;
constexpr size_t kFixedHeaderBytes = 8 + 4 + 4 + 8 + 4 + 4 + 8 * 14;
constexpr size_t kTileBytes = 32;
constexpr size_t kSinkBuffer = size_t{1} << 20;
constexpr uint32_t kMaxTiles = 1u << 24;

enum ChannelBit : uint32_t { kRgb = 1, kIntensity = 2, kLabel = 4, kObjectId = 8 };

uint32_t Bits(const ViewChannels& c) {
  return (c.rgb ? kRgb : 0u) | (c.intensity ? kIntensity : 0u) | (c.label ? kLabel : 0u) |
         (c.object_id ? kObjectId : 0u);
}

// Appends little-endian values to a fixed buffer flushed into the sink. A
// value is stored in place (no vector growth per value): the channels of a
// 20M-point view are ~120M values, and this loop was the view build's
// largest single cost.
class Encoder {
 public:
  explicit Encoder(const ByteSink& sink) : sink_(sink), buffer_(kSinkBuffer) {}
  template <typename T>
  void Put(T v) {
    if (used_ + sizeof(T) > buffer_.size()) (void)Flush();
    io::StoreLE(buffer_.data() + used_, v);
    used_ += sizeof(T);
  }
  void PutVec(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) Put<double>(v[i]);
  }
  Status Flush() {
    if (status_.ok() && used_ > 0) status_ = sink_(buffer_.data(), used_);
    used_ = 0;
    return status_;
  }

 private:
  const ByteSink& sink_;
  std::vector<uint8_t> buffer_;
  size_t used_ = 0;
  Status status_;
};

// Intensities as 0..65535: clouds store [0, 1] (scanners) or raw counts (LAS).
float IntensityScale(const std::vector<float>& intensity) {
  float top = 0.0f;
  for (float v : intensity) {
    if (std::isfinite(v)) top = std::max(top, v);
  }
  return top > 1.0f ? 65535.0f / top : 65535.0f;
}

void WriteChannels(const PointCloud& cloud, const ViewLod& lod, const ViewChannels& channels, Encoder& out) {
  for (uint32_t i : lod.order) {
    const Eigen::Vector3f& p = cloud.positions()[i];
    out.Put<float>(p.x());
    out.Put<float>(p.y());
    out.Put<float>(p.z());
  }
  if (channels.rgb) {
    for (uint32_t i : lod.order) {
      const Rgb16& c = cloud.colors()[i];
      out.Put<uint8_t>(static_cast<uint8_t>(c.r >> 8));
      out.Put<uint8_t>(static_cast<uint8_t>(c.g >> 8));
      out.Put<uint8_t>(static_cast<uint8_t>(c.b >> 8));
    }
  }
  if (channels.intensity) {
    const float scale = IntensityScale(cloud.intensity());
    for (uint32_t i : lod.order) {
      const float v = cloud.intensity()[i];
      const float q = std::isfinite(v) ? std::clamp(v * scale, 0.0f, 65535.0f) : 0.0f;
      out.Put<uint16_t>(static_cast<uint16_t>(std::lround(q)));
    }
  }
  if (channels.label) {
    for (uint32_t i : lod.order) out.Put<int32_t>(cloud.labels()[i]);
  }
  if (channels.object_id) {
    for (uint32_t i : lod.order) out.Put<int32_t>(cloud.object_ids()[i]);
  }
}

// Reads little-endian values from a byte buffer, naming offsets in errors.
class Decoder {
 public:
  Decoder(const std::vector<uint8_t>& bytes, uint64_t base) : bytes_(bytes), base_(base) {}
  template <typename T>
  T Get() {
    T v{};
    if (at_ + sizeof(T) <= bytes_.size()) v = io::LoadLE<T>(bytes_.data() + at_);
    at_ += sizeof(T);
    return v;
  }
  Eigen::Vector3d GetVec() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Get<double>();
    return v;
  }
  uint64_t offset() const { return base_ + at_; }

 private:
  const std::vector<uint8_t>& bytes_;
  uint64_t base_;
  size_t at_ = 0;
};

Error Bad(const std::string& what, uint64_t offset, const std::string& why) {
  return MakeError(ErrorCode::kInvalidData, what + ": byte " + std::to_string(offset) + ": " + why);
}

Result<std::vector<uint8_t>> ReadExactly(const ReadAt& read, uint64_t offset, size_t n, const std::string& what) {
  std::vector<uint8_t> bytes(n);
  size_t got = 0;
  while (got < n) {
    auto r = read(offset + got, bytes.data() + got, n - got);
    if (!r.ok()) return MakeError(r.error().code, what + ": " + r.error().message);
    if (*r == 0) return Bad(what, offset + got, "file ends early (truncated view)");
    got += *r;
  }
  return bytes;
}

void SetSections(ViewLodHeader& h) {
  const uint64_t n = h.point_count;
  h.positions_at = kFixedHeaderBytes + kTileBytes * h.tiles.size();
  uint64_t at = h.positions_at + 12 * n;
  h.rgb_at = at;
  if (h.channels.rgb) at += 3 * n;
  h.intensity_at = at;
  if (h.channels.intensity) at += 2 * n;
  h.labels_at = at;
  if (h.channels.label) at += 4 * n;
  h.object_ids_at = at;
  if (h.channels.object_id) at += 4 * n;
  h.file_size = at;
}

Status CheckTiles(const ViewLodHeader& h, const std::string& what) {
  uint64_t next = 0;
  for (size_t i = 0; i < h.tiles.size(); ++i) {
    const ViewTileRange& t = h.tiles[i];
    const uint64_t at = kFixedHeaderBytes + kTileBytes * i;
    const bool parent_ok = i == 0 ? t.parent == -1
                                  : t.parent >= 0 && static_cast<size_t>(t.parent) < i &&
                                        h.tiles[static_cast<size_t>(t.parent)].level < t.level;
    if (t.level >= h.level_count || t.count == 0 || t.first != next || !parent_ok) {
      return Bad(what, at, "tile " + std::to_string(i) + " does not continue the tile table");
    }
    const uint64_t cells = uint64_t{1} << t.level;
    if (t.x >= cells || t.y >= cells || t.z >= cells) return Bad(what, at, "tile " + std::to_string(i) + " lies outside the cube");
    next += t.count;
  }
  if (next != h.point_count) {
    return Bad(what, kFixedHeaderBytes, "the tiles hold " + std::to_string(next) + " points, the header says " +
                                            std::to_string(h.point_count));
  }
  return Status::Ok();
}

}  // namespace

ViewChannels ChannelsOf(const PointCloud& cloud) {
  ViewChannels c;
  c.rgb = cloud.has_colors();
  c.intensity = cloud.has_intensity();
  c.label = cloud.has_labels();
  c.object_id = cloud.has_object_ids();
  return c;
}

Status WriteViewLodFile(const PointCloud& cloud, const ViewLod& lod, const ByteSink& sink) {
  const ViewChannels channels = ChannelsOf(cloud);
  Encoder out(sink);
  for (char c : kMagic) out.Put<uint8_t>(static_cast<uint8_t>(c));
  out.Put<uint32_t>(kVersion);
  out.Put<uint32_t>(Bits(channels));
  out.Put<uint64_t>(lod.order.size());
  out.Put<uint32_t>(static_cast<uint32_t>(lod.tiles.size()));
  out.Put<uint32_t>(lod.level_count);
  out.PutVec(cloud.origin());
  out.PutVec(lod.bounds.min);
  out.PutVec(lod.bounds.max);
  out.PutVec(lod.cube_min);
  out.Put<double>(lod.cube_size);
  out.Put<double>(lod.root_cell_size);
  for (const ViewTileRange& t : lod.tiles) {
    out.Put<uint32_t>(t.level);
    out.Put<uint32_t>(t.x);
    out.Put<uint32_t>(t.y);
    out.Put<uint32_t>(t.z);
    out.Put<int32_t>(t.parent);
    out.Put<uint32_t>(t.count);
    out.Put<uint64_t>(t.first);
  }
  WriteChannels(cloud, lod, channels, out);
  return out.Flush();
}

Result<ViewLodHeader> ReadViewLodHeader(const ReadAt& read, uint64_t file_size, const std::string& what) {
  auto fixed = ReadExactly(read, 0, kFixedHeaderBytes, what);
  if (!fixed.ok()) return fixed.error();
  if (std::memcmp(fixed->data(), kMagic, sizeof(kMagic)) != 0) return Bad(what, 0, "not a view file (magic)");
  Decoder in(*fixed, 0);
  for (size_t i = 0; i < sizeof(kMagic); ++i) (void)in.Get<uint8_t>();
  if (const uint32_t version = in.Get<uint32_t>(); version != kVersion) {
    return Bad(what, 8, "view file version " + std::to_string(version) + ", this server reads " + std::to_string(kVersion));
  }
  ViewLodHeader h;
  const uint32_t bits = in.Get<uint32_t>();
  h.channels = {(bits & kRgb) != 0, (bits & kIntensity) != 0, (bits & kLabel) != 0, (bits & kObjectId) != 0};
  h.point_count = in.Get<uint64_t>();
  const uint32_t tile_count = in.Get<uint32_t>();
  h.level_count = in.Get<uint32_t>();
  if (tile_count == 0 || tile_count > kMaxTiles) return Bad(what, 24, "tile count " + std::to_string(tile_count));
  h.origin = in.GetVec();
  h.bounds.min = in.GetVec();
  h.bounds.max = in.GetVec();
  h.cube_min = in.GetVec();
  h.cube_size = in.Get<double>();
  h.root_cell_size = in.Get<double>();
  if (!(h.cube_size > 0.0) || !std::isfinite(h.cube_size)) return Bad(what, in.offset() - 16, "cube size is not positive");
  h.tiles.resize(tile_count);
  SetSections(h);
  if (h.file_size != file_size) {
    return Bad(what, std::min(h.file_size, file_size), "the header needs " + std::to_string(h.file_size) +
                                                           " bytes, the file has " + std::to_string(file_size));
  }
  auto table = ReadExactly(read, kFixedHeaderBytes, kTileBytes * tile_count, what);
  if (!table.ok()) return table.error();
  Decoder tiles(*table, kFixedHeaderBytes);
  for (ViewTileRange& t : h.tiles) {
    t.level = tiles.Get<uint32_t>();
    t.x = tiles.Get<uint32_t>();
    t.y = tiles.Get<uint32_t>();
    t.z = tiles.Get<uint32_t>();
    t.parent = tiles.Get<int32_t>();
    t.count = tiles.Get<uint32_t>();
    t.first = tiles.Get<uint64_t>();
  }
  if (auto st = CheckTiles(h, what); !st.ok()) return st.error();
  return h;
}

Result<ViewTilePart> ReadViewTilePart(const ReadAt& read, const ViewLodHeader& header, uint32_t tile,
                                      uint32_t first, uint32_t count, const std::string& what) {
  if (tile >= header.tiles.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "tile " + std::to_string(tile) + ": the view has " + std::to_string(header.tiles.size()) + " tiles");
  }
  const ViewTileRange& t = header.tiles[tile];
  if (count == 0 || uint64_t{first} + count > t.count) {
    return MakeError(ErrorCode::kInvalidArgument, "tile " + std::to_string(tile) + ": points " + std::to_string(first) +
                                                      "+" + std::to_string(count) + " outside its " +
                                                      std::to_string(t.count));
  }
  ViewTilePart part;
  part.tile = tile;
  part.first = first;
  part.count = count;
  const uint64_t point = t.first + first;
  auto section = [&](uint64_t at, size_t width, std::string& out) -> Status {
    auto bytes = ReadExactly(read, at + width * point, width * count, what);
    if (!bytes.ok()) return bytes.error();
    out.assign(reinterpret_cast<const char*>(bytes->data()), bytes->size());
    return Status::Ok();
  };
  if (auto st = section(header.positions_at, 12, part.positions); !st.ok()) return st.error();
  if (header.channels.rgb) {
    if (auto st = section(header.rgb_at, 3, part.rgb); !st.ok()) return st.error();
  }
  if (header.channels.intensity) {
    if (auto st = section(header.intensity_at, 2, part.intensity); !st.ok()) return st.error();
  }
  if (header.channels.label) {
    if (auto st = section(header.labels_at, 4, part.labels); !st.ok()) return st.error();
  }
  if (header.channels.object_id) {
    if (auto st = section(header.object_ids_at, 4, part.object_ids); !st.ok()) return st.error();
  }
  return part;
}

}  // namespace asbuilt::views
