// ASPRS LAS 1.0-1.4 point clouds (point data record formats 0-10).
//
// Reading maps the LAS record onto the PointCloud: intensity -> intensity,
// classification -> labels, RGB -> colors (16 bit as stored); every other
// record field becomes an extra ScalarField (see las_fields.h for names and
// types) so that a LAS -> LAS round trip keeps it. Coordinates are computed
// as X * scale + offset in double, then stored around an origin near the
// header bounds' centre (LocalFrameBuilder), which keeps 1 mm at UTM scale.
//
// LAZ (LASzip-compressed LAS) is recognised and refused with a clear
// kUnsupportedFormat error. WriteLas picks the point format from the cloud's
// channels (las_write_plan.h documents the rule) and writes atomically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/base/read_options.h"

namespace asbuilt::io {

Result<ReadResult> ReadLas(const std::string& path, const ReadOptions& options = {});
Status WriteLas(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

// True for a LASzip-compressed file (LAZ): the caller refuses it with a clear message.
// `header` holds the file's first `size` bytes; with the VLRs included (the
// first offset_to_point_data bytes) the "laszip encoded" VLR is found too.
bool IsLazHeader(const uint8_t* header, size_t size);

}  // namespace asbuilt::io
