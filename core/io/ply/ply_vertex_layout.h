// How the properties of a PLY vertex element map onto PointCloud channels
// (x/y/z, normals, colours, intensity, ...) and where each scalar sits in a
// record. List properties of the vertex cannot be stored per point; they are
// skipped (the reader warns) but still walked over in the data.
#pragma once

#include <string>
#include <vector>

#include "core/io/ply/ply_header.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

struct PlyVertexLayout {
  // One per scalar property, in property order.
  std::vector<DecodedField> fields;
  // Offset of fields[j] in a packed record of the scalar properties only
  // (lists removed). Without lists this is the file's own record layout.
  std::vector<size_t> packed_offsets;
  size_t packed_size = 0;
  std::vector<std::string> skipped_lists;
};

// Fails (kInvalidData, naming the header line) when x, y or z is missing.
Result<PlyVertexLayout> MakePlyVertexLayout(const PlyElement& vertex, const FileReader& reader);

}  // namespace asbuilt::io
