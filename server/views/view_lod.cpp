#include "server/views/view_lod.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

namespace asbuilt::views {
namespace {

constexpr uint32_t kMaxLevels = 12;
constexpr uint32_t kMaxFinestBits = 20;  // 3 x 20 bits fit a 64-bit Morton code
constexpr uint8_t kUnassigned = 0xff;
// Points alone in their cell at levels 0 and 1 wait for level 2 (or the last):
// finer cells are often a point each on real surfaces, coarse ones are not.
constexpr uint32_t kIsolatedLevels = 2;

struct CodedPoint {
  uint64_t code;   // Morton code of the finest grid cell
  uint32_t index;  // into the cloud
};

// Spreads the low 21 bits of v so there are two zero bits between each.
uint64_t Spread3(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

uint32_t Compact3(uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v ^ (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v ^ (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v ^ (v >> 16)) & 0x1f00000000ffffULL;
  v = (v ^ (v >> 32)) & 0x1fffff;
  return static_cast<uint32_t>(v);
}

Status CheckOptions(const ViewLodOptions& o) {
  if (o.root_grid < 2 || o.root_grid > 1024 || !std::has_single_bit(o.root_grid)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "root_grid: must be a power of two in 2..1024, got " + std::to_string(o.root_grid));
  }
  if (o.max_levels < 1 || o.max_levels > kMaxLevels) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "max_levels: must be in 1.." + std::to_string(kMaxLevels) + ", got " + std::to_string(o.max_levels));
  }
  const uint32_t finest_bits = static_cast<uint32_t>(std::countr_zero(o.root_grid)) + o.max_levels - 1;
  if (finest_bits > kMaxFinestBits) {
    return MakeError(ErrorCode::kInvalidArgument, "root_grid * 2^(max_levels-1): must be at most 2^20, got 2^" +
                                                      std::to_string(finest_bits));
  }
  return Status::Ok();
}

bool Finite(const Eigen::Vector3f& p) { return p.allFinite(); }

// The finite points with their finest-grid Morton codes, sorted by code.
std::vector<CodedPoint> CodePoints(const PointCloud& cloud, const ViewLod& lod, uint32_t finest_bits) {
  const Eigen::Vector3d local_min = lod.cube_min - cloud.origin();
  const double cells = static_cast<double>(uint64_t{1} << finest_bits);
  const double scale = cells / lod.cube_size;
  const auto top = static_cast<int64_t>(cells) - 1;
  std::vector<CodedPoint> coded;
  coded.reserve(cloud.size());
  const auto& positions = cloud.positions();
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!Finite(positions[i])) continue;
    uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double t = (static_cast<double>(positions[i][axis]) - local_min[axis]) * scale;
      const int64_t cell = std::clamp<int64_t>(static_cast<int64_t>(std::floor(t)), 0, top);
      code |= Spread3(static_cast<uint64_t>(cell)) << (2 - axis);
    }
    coded.push_back({code, static_cast<uint32_t>(i)});
  }
  std::sort(coded.begin(), coded.end(), [](const CodedPoint& a, const CodedPoint& b) {
    return a.code != b.code ? a.code < b.code : a.index < b.index;
  });
  return coded;
}

// Gives `level` to one not yet assigned point of every grid cell (a run of
// equal code >> shift); returns how many points are still unassigned. With
// `skip_isolated`, a point alone in its cell is left for a finer level:
// outliers and mixed pixels are alone at coarse levels, and would otherwise
// make up much of the first view of a scan.
uint64_t AssignLevel(const std::vector<CodedPoint>& coded, uint32_t shift, uint8_t level, bool skip_isolated,
                     std::vector<uint8_t>& levels) {
  uint64_t unassigned = 0;
  size_t begin = 0;
  while (begin < coded.size()) {
    const uint64_t cell = coded[begin].code >> shift;
    size_t end = begin + 1;
    while (end < coded.size() && (coded[end].code >> shift) == cell) ++end;
    // Start in the middle of the cell's run: in Morton order that is a point
    // near the cell's centre more often than the first one.
    const size_t n = end - begin;
    if (skip_isolated && n == 1) {
      unassigned += levels[begin] == kUnassigned ? 1 : 0;
      begin = end;
      continue;
    }
    bool taken = false;
    for (size_t k = 0; k < n; ++k) {
      const size_t at = begin + (n / 2 + k) % n;
      if (levels[at] != kUnassigned) continue;
      if (!taken) {
        levels[at] = level;
        taken = true;
      } else {
        ++unassigned;
      }
    }
    begin = end;
  }
  return unassigned;
}

int32_t FindAncestor(const ViewLod& lod, const std::vector<size_t>& level_begin, uint32_t level, uint64_t key) {
  for (uint32_t up = level; up-- > 0;) {
    key >>= 3;
    const auto first = lod.tiles.begin() + static_cast<std::ptrdiff_t>(level_begin[up]);
    const auto last = lod.tiles.begin() + static_cast<std::ptrdiff_t>(level_begin[up + 1]);
    const auto it = std::lower_bound(first, last, key, [](const ViewTileRange& t, uint64_t k) {
      return ((Spread3(t.x) << 2) | (Spread3(t.y) << 1) | Spread3(t.z)) < k;
    });
    if (it != last && ((Spread3(it->x) << 2) | (Spread3(it->y) << 1) | Spread3(it->z)) == key) {
      return static_cast<int32_t>(it - lod.tiles.begin());
    }
  }
  return -1;
}

// Cuts each level's points (in Morton order) into octree cells of the level's depth.
void MakeTiles(const std::vector<CodedPoint>& coded, const std::vector<uint8_t>& levels, uint32_t finest_bits,
               ViewLod& lod) {
  std::vector<uint64_t> per_level(lod.level_count + 1, 0);
  for (uint8_t l : levels) ++per_level[l + 1];
  for (uint32_t l = 0; l < lod.level_count; ++l) per_level[l + 1] += per_level[l];
  lod.order.resize(coded.size());
  std::vector<uint64_t> fill(per_level.begin(), per_level.end() - 1);
  for (size_t i = 0; i < coded.size(); ++i) lod.order[fill[levels[i]]++] = static_cast<uint32_t>(i);

  std::vector<size_t> level_begin(lod.level_count + 1, 0);
  for (uint32_t l = 0; l < lod.level_count; ++l) {
    level_begin[l] = lod.tiles.size();
    const uint32_t shift = 3 * (finest_bits - l);
    for (uint64_t i = per_level[l]; i < per_level[l + 1];) {
      const uint64_t key = coded[lod.order[i]].code >> shift;
      uint64_t j = i + 1;
      while (j < per_level[l + 1] && (coded[lod.order[j]].code >> shift) == key) ++j;
      ViewTileRange tile;
      tile.level = l;
      tile.x = Compact3(key >> 2);
      tile.y = Compact3(key >> 1);
      tile.z = Compact3(key);
      tile.first = i;
      tile.count = static_cast<uint32_t>(j - i);
      tile.parent = l == 0 ? -1 : FindAncestor(lod, level_begin, l, key);
      lod.tiles.push_back(tile);
      i = j;
    }
  }
  level_begin[lod.level_count] = lod.tiles.size();
  // From positions in `coded` to the cloud's own point indices.
  for (uint32_t& o : lod.order) o = coded[o].index;
}

}  // namespace

Bounds3d OctreeCellBounds(const Eigen::Vector3d& cube_min, double cube_size, const ViewTileRange& tile) {
  const double size = cube_size / static_cast<double>(uint64_t{1} << tile.level);
  Bounds3d b;
  b.min = cube_min + size * Eigen::Vector3d(tile.x, tile.y, tile.z);
  b.max = b.min + Eigen::Vector3d::Constant(size);
  return b;
}

Result<ViewLod> BuildViewLod(const PointCloud& cloud, const ViewLodOptions& options, const Progress& progress) {
  if (auto st = CheckOptions(options); !st.ok()) return st.error();
  if (cloud.size() > std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kInvalidArgument, "a view holds at most 2^32-1 points, the cloud has " +
                                                      std::to_string(cloud.size()));
  }
  ViewLod lod;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (Finite(cloud.positions()[i])) lod.bounds.Extend(cloud.GlobalPosition(i));
  }
  if (lod.bounds.empty()) return MakeError(ErrorCode::kDegenerate, "the cloud has no finite point to view");
  lod.cube_min = lod.bounds.min;
  // A flat or single-point cloud still needs a cube of some size.
  lod.cube_size = std::max(lod.bounds.size().maxCoeff() * (1.0 + 1e-9), 1e-3);
  lod.root_cell_size = lod.cube_size / options.root_grid;
  const uint32_t root_bits = static_cast<uint32_t>(std::countr_zero(options.root_grid));
  const uint32_t finest_bits = root_bits + options.max_levels - 1;
  if (!progress.Update("view: sorting", 0.0)) return MakeError(ErrorCode::kCancelled, "cancelled");
  const std::vector<CodedPoint> coded = CodePoints(cloud, lod, finest_bits);

  std::vector<uint8_t> levels(coded.size(), kUnassigned);
  uint64_t left = coded.size();
  uint32_t level = 0;
  for (; level + 1 < options.max_levels && left > 0; ++level) {
    if (!progress.Update("view: levels", 0.4 + 0.5 * level / options.max_levels)) {
      return MakeError(ErrorCode::kCancelled, "cancelled");
    }
    const uint32_t shift = 3 * (finest_bits - root_bits - level);
    const bool skip_isolated = level < kIsolatedLevels && level + 1 < options.max_levels;
    left = AssignLevel(coded, shift, static_cast<uint8_t>(level), skip_isolated, levels);
    // A cloud of isolated points only (very sparse) still needs a root.
    if (level == 0 && left == coded.size()) left = AssignLevel(coded, shift, 0, false, levels);
  }
  if (left > 0) {
    for (uint8_t& l : levels) {
      if (l == kUnassigned) l = static_cast<uint8_t>(level);
    }
    ++level;
  }
  lod.level_count = level;
  if (!progress.Update("view: tiles", 0.9)) return MakeError(ErrorCode::kCancelled, "cancelled");
  MakeTiles(coded, levels, finest_bits, lod);
  progress.Update("view: tiles", 1.0);
  return lod;
}

}  // namespace asbuilt::views
