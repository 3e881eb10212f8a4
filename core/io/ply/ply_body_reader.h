// Walks the data section of a PLY file element by element: vertices are
// decoded into the cloud, every other element (faces, edges, ...) is parsed
// through and discarded, lists included, so a file whose counts or list
// lengths lie is caught wherever it lies.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/base/file_reader.h"
#include "core/io/ply/ply_header.h"
#include "core/io/ply/ply_vertex_layout.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

class PlyBodyReader {
 public:
  PlyBodyReader(FileReader& reader, const PlyHeader& header);

  // Before any allocation: the data the header declares must fit in the file.
  Status CheckDeclaredSize() const;
  Status ReadVertices(const PlyElement& vertex, const PlyVertexLayout& layout,
                      PointRecordDecoder& decoder);
  Status SkipElement(const PlyElement& element);
  // After the last element: only whitespace (ascii) or nothing (binary) may follow.
  Status CheckEnd();

 private:
  Status ReadBinaryFixed(const PlyElement& vertex, const PlyVertexLayout& layout,
                         PointRecordDecoder& decoder);
  Status ReadPacked(const PlyElement& vertex, const PlyVertexLayout& layout,
                    PointRecordDecoder& decoder);
  // Reads record `index` of `element`; scalar values go to `packed` when a
  // layout is given (vertices), lists are checked and skipped.
  Status ReadBinaryRecord(const PlyElement& element, uint64_t index, const PlyVertexLayout* layout,
                          uint8_t* packed);
  Status ReadAsciiRecord(const PlyElement& element, uint64_t index, const PlyVertexLayout* layout,
                         uint8_t* packed, uint64_t& line_offset);
  Status ReadListLength(const PlyElement& element, uint64_t index, const PlyProperty& p,
                        uint64_t& length);
  Status Truncated(const PlyElement& element, uint64_t index, uint64_t at) const;
  Status Cancelled() const;

  FileReader& reader_;
  const PlyHeader& header_;
  bool big_endian_;
  std::string line_;
  std::vector<std::string_view> tokens_;
};

}  // namespace asbuilt::io
