// The file a view is cached as (a blob of the store's derived-data cache):
// a header with the tile table, then each per-point channel as one array in
// tile order, so a tile is a few positional reads and the file is never
// loaded whole. Little-endian throughout:
//
//   "ASBVIEW1", u32 version, u32 channel bits (1 rgb, 2 intensity, 4 label,
//   8 object_id), u64 points, u32 tiles, u32 levels, f64 origin[3],
//   bounds min[3], max[3], cube min[3], cube size, root cell size; then per
//   tile u32 level, x, y, z, i32 parent, u32 count, u64 first (32 bytes);
//   then f32 xyz per point (offsets from origin), u8 rgb, u16 intensity,
//   i32 label, i32 object id, each only when its bit is set.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "server/views/view_lod.h"

namespace asbuilt::views {

struct ViewChannels {
  bool rgb = false;
  bool intensity = false;
  bool label = false;
  bool object_id = false;
};

struct ViewLodHeader {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Bounds3d bounds;
  Eigen::Vector3d cube_min = Eigen::Vector3d::Zero();
  double cube_size = 0.0;
  double root_cell_size = 0.0;
  uint32_t level_count = 0;
  uint64_t point_count = 0;
  ViewChannels channels;
  std::vector<ViewTileRange> tiles;
  // Where each channel's array starts (bytes from the file's start).
  uint64_t positions_at = 0, rgb_at = 0, intensity_at = 0, labels_at = 0, object_ids_at = 0;
  uint64_t file_size = 0;
};

// Receives the file's bytes in order.
using ByteSink = std::function<Status(const void* data, size_t n)>;
// Up to n bytes at offset; fewer only at the end.
using ReadAt = std::function<Result<size_t>(uint64_t offset, void* buffer, size_t n)>;

// The channels of `cloud` a view carries.
ViewChannels ChannelsOf(const PointCloud& cloud);

// Writes `lod` of `cloud` (the cloud it was built from). Errors are the sink's.
Status WriteViewLodFile(const PointCloud& cloud, const ViewLod& lod, const ByteSink& sink);

// kInvalidData naming `what` and the byte offset for a file that is not a
// view, truncated, or whose tile table does not hold together.
Result<ViewLodHeader> ReadViewLodHeader(const ReadAt& read, uint64_t file_size, const std::string& what);

// Points [first, first + count) of one tile, each channel's raw little-endian bytes.
struct ViewTilePart {
  uint32_t tile = 0;
  uint32_t first = 0;
  uint32_t count = 0;
  std::string positions, rgb, intensity, labels, object_ids;
};

// kInvalidArgument for a tile or range outside the header; kInvalidData for a short read.
Result<ViewTilePart> ReadViewTilePart(const ReadAt& read, const ViewLodHeader& header, uint32_t tile,
                                      uint32_t first, uint32_t count, const std::string& what);

}  // namespace asbuilt::views
