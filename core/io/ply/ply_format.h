// PLY point clouds (Stanford polygon format): ascii, binary little and big
// endian 1.0. Reads the vertex element into a PointCloud (other elements such
// as faces are parsed through and ignored); writes a vertex-only file.
//
// Vertex properties: x y z; nx ny nz -> normals; red green blue (also
// diffuse_*) -> colours (uchar *257, ushort as is, float 0..1); intensity,
// scalar_intensity, reflectance -> intensity; curvature; label, class,
// classification, scalar_label -> labels; object_id, instance -> object ids.
// Every other scalar property becomes an extra field of its own type and is
// written back with that type. "comment crs ..." / "comment units ..." carry
// the coordinate system.
#pragma once

#include <string>

#include "core/common/error.h"
#include "core/io/base/read_options.h"

namespace asbuilt::io {

Result<ReadResult> ReadPly(const std::string& path, const ReadOptions& options = {});

// options.encoding: kBinary (little endian), kBinaryBigEndian or kAscii.
// Coordinates are float or double per UseDoubleCoordinates(cloud, options.precision).
Status WritePly(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace asbuilt::io
