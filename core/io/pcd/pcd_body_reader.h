// The data section of a PCD file: binary records, PCL's binary_compressed
// (LZF of field-major data) or ascii lines, decoded into the cloud; plus the
// checks around it (declared size before allocating, nothing after the end).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/io/base/file_reader.h"
#include "core/io/pcd/pcd_field_layout.h"
#include "core/io/pcd/pcd_header.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

class PcdBodyReader {
 public:
  PcdBodyReader(FileReader& reader, const PcdHeader& header, const PcdLayout& layout,
                PointRecordDecoder& decoder)
      : reader_(reader), header_(header), layout_(layout), decoder_(decoder) {}

  // Before any allocation: the points the header declares must fit in the file.
  Status CheckDeclaredSize() const;
  // Decodes every point (reader at the header's data_offset).
  Status Read();
  // After the data: only blank lines (ascii) or PCL's zero padding (binary).
  Status CheckEnd();

 private:
  Status ReadBinary();
  Status ReadCompressed();
  Status ReadAscii();
  Status ParseAsciiLine(uint64_t index, uint64_t at, uint8_t* record);
  Status Cancelled() const {
    return MakeError(ErrorCode::kCancelled, reader_.path() + ": reading cancelled");
  }
  std::vector<ColumnView> RecordColumns(const uint8_t* records) const {
    std::vector<ColumnView> columns;
    for (const auto& s : layout_.slots) columns.push_back({records + s.record_offset, header_.point_size});
    return columns;
  }

  FileReader& reader_;
  const PcdHeader& header_;
  const PcdLayout& layout_;
  PointRecordDecoder& decoder_;
  std::string line_;
  std::vector<std::string_view> tokens_;
};

}  // namespace asbuilt::io
