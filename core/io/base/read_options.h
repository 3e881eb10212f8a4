// Options and reports shared by every point-cloud reader and writer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/progress.h"

namespace asbuilt::io {

enum class NonFinitePolicy {
  kError,  // a NaN/Inf coordinate is an error naming its byte offset
  kDrop,   // skipped and counted in ReadReport::non_finite_dropped
};

// How a delimited text file (XYZ, CSV, PTS, ASC) maps columns to attributes.
// `columns` is a comma-separated list, one name per column, e.g.
// "x,y,z,intensity,r,g,b" or "x,y,z,_,nx,ny,nz" ('_' skips a column).
// Known names: x y z nx ny nz r g b (0-255) intensity label object_id;
// any other name becomes an extra float64 field. Empty = auto-detect from a
// header line or the column count.
struct TextColumns {
  std::string columns;
  char delimiter = 0;       // 0 = auto (comma, semicolon, tab or whitespace)
  int skip_lines = -1;      // -1 = auto (a header line is detected)
};

struct ReadOptions {
  // Default is to refuse: a NaN coordinate usually means a broken export. The
  // PCD reader drops NaNs of organized clouds (height > 1) regardless, since
  // there NaN is the format's marker for "no return", and reports the count.
  NonFinitePolicy non_finite = NonFinitePolicy::kError;
  TextColumns text;
  Progress progress;
};

struct ReadReport {
  std::string format;  // e.g. "ply binary_little_endian 1.0", "las 1.4 point format 6"
  uint64_t declared_points = 0;
  uint64_t points_read = 0;
  uint64_t non_finite_dropped = 0;
  std::vector<std::string> kept_fields;  // unknown attributes kept as extra fields
  std::vector<std::string> warnings;
};

struct ReadResult {
  PointCloud cloud;
  ReadReport report;
};

enum class CoordinatePrecision {
  kAuto,     // float64 when global coordinates would lose mm precision in float32
  kFloat32,
  kFloat64,
};

enum class Encoding {
  kBinary,           // binary little endian (PLY, PCD binary, LAS is always binary)
  kBinaryBigEndian,  // PLY only
  kAscii,
  kBinaryCompressed, // PCD only
};

struct WriteOptions {
  Encoding encoding = Encoding::kBinary;
  CoordinatePrecision precision = CoordinatePrecision::kAuto;
  double las_scale = 0.0;  // 0 = auto: 0.0001, 0.001 or 0.01 m, the finest that fits int32
  int las_minor_version = 0;  // 0 = auto: 1.2 for formats 0-3, 1.4 for 6-10 / needed
  TextColumns text;        // columns/delimiter for XYZ/CSV/PTS output
  Progress progress;
};

// What every writer checks first: kInvalidArgument naming `path` for an
// empty cloud (no format here holds zero points usefully) or an inconsistent
// one (channel sizes, non-finite positions).
Status CheckWritable(const std::string& path, const PointCloud& cloud);

// True when `cloud` needs float64 coordinates in a file to keep 1 mm.
bool NeedsDoubleCoordinates(const PointCloud& cloud);
bool UseDoubleCoordinates(const PointCloud& cloud, CoordinatePrecision precision);

}  // namespace asbuilt::io
