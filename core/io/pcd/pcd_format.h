// PCD point clouds (PCL's Point Cloud Data format, VERSION 0.7): DATA ascii,
// binary and binary_compressed (LZF of the field-major data).
//
// Fields: x y z; normal_x normal_y normal_z; curvature; rgb / rgba (packed
// 0x00RRGGBB, 8-bit -> 16-bit colour by *257; alpha is not kept); intensity;
// label; object_id; '_' padding skipped; COUNT 2..16 -> extra fields
// name_0..name_{n-1}, wider COUNTs skipped with a warning; any other field ->
// an extra field of its own type.
//
// Organized clouds (HEIGHT > 1) mark "no return" with NaN: those points are
// dropped and counted whatever options.non_finite says. A VIEWPOINT is the
// sensor pose, not a transform of the data: the data are kept as stored and a
// non-identity VIEWPOINT is reported as a warning. "# crs" / "# units" header
// comments carry the coordinate system.
#pragma once

#include <string>

#include "core/common/error.h"
#include "core/io/base/read_options.h"

namespace asbuilt::io {

Result<ReadResult> ReadPcd(const std::string& path, const ReadOptions& options = {});

// options.encoding: kBinary, kAscii or kBinaryCompressed. Coordinates F 4 or
// F 8 per UseDoubleCoordinates(cloud, options.precision); colours are packed
// PCL style as 0x00RRGGBB (F 4, or U 4 in ascii as PCL writes it) and so
// reduced to 8 bits per channel (a header comment says so).
Status WritePcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace asbuilt::io
