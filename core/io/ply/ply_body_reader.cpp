#include "core/io/ply/ply_body_reader.h"

#include <algorithm>

#include "core/io/base/endian.h"
#include "core/io/base/ascii_values.h"

namespace asbuilt::io {
namespace {

// Decode in batches of about this many bytes: big enough to amortise the
// per-batch work, small enough to stay in cache and inside FileReader's buffer.
constexpr size_t kBatchBytes = size_t{1} << 20;
constexpr size_t kAsciiBatchPoints = 4096;
constexpr const char* kStage = "read ply";

std::string RecordName(const PlyElement& e, uint64_t index) {
  return "element '" + e.name + "' record " + std::to_string(index);
}

template <typename T>
int64_t LoadCount(const uint8_t* p, bool big_endian) {
  return static_cast<int64_t>(big_endian ? LoadBE<T>(p) : LoadLE<T>(p));
}

// A list length of the given integer type; false for a negative or > 2^62 value.
bool DecodeListLength(ScalarType type, const uint8_t* p, bool big_endian, uint64_t& length) {
  int64_t v = 0;
  switch (type) {
    case ScalarType::kInt8: v = LoadCount<int8_t>(p, big_endian); break;
    case ScalarType::kUInt8: v = LoadCount<uint8_t>(p, big_endian); break;
    case ScalarType::kInt16: v = LoadCount<int16_t>(p, big_endian); break;
    case ScalarType::kUInt16: v = LoadCount<uint16_t>(p, big_endian); break;
    case ScalarType::kInt32: v = LoadCount<int32_t>(p, big_endian); break;
    case ScalarType::kUInt32: v = LoadCount<uint32_t>(p, big_endian); break;
    default: return false;  // the header parser admits integer count types only
  }
  if (v < 0) return false;
  length = static_cast<uint64_t>(v);
  return true;
}

}  // namespace

PlyBodyReader::PlyBodyReader(FileReader& reader, const PlyHeader& header)
    : reader_(reader),
      header_(header),
      big_endian_(header.encoding == PlyEncoding::kBinaryBigEndian) {}

Status PlyBodyReader::Cancelled() const {
  return MakeError(ErrorCode::kCancelled, reader_.path() + ": reading cancelled");
}

Status PlyBodyReader::Truncated(const PlyElement& element, uint64_t index, uint64_t at) const {
  return reader_.ErrorAt(at, "file is truncated: it ends in " + RecordName(element, index) + " of " +
                                 std::to_string(element.count));
}

Status PlyBodyReader::CheckDeclaredSize() const {
  const uint64_t available = reader_.size() - header_.data_offset;
  uint64_t needed = 0;
  for (const auto& e : header_.elements) {
    // Least bytes a record can take: binary with empty lists, or ascii with
    // one-character values and single separators.
    const uint64_t per_record = header_.encoding == PlyEncoding::kAscii
                                    ? 2 * uint64_t{e.MinAsciiTokens()}
                                    : uint64_t{e.MinBinaryRecordSize()};
    if (per_record == 0) continue;
    if (e.count > (available + 1) / per_record || needed + e.count * per_record > available + 1) {
      return reader_.ErrorAt(header_.data_offset,
                             "the header declares " + std::to_string(e.count) + " '" + e.name +
                                 "' records of at least " + std::to_string(per_record) +
                                 " bytes, but only " + std::to_string(available) +
                                 " bytes of data follow the header");
    }
    needed += e.count * per_record;
  }
  return Status::Ok();
}

Status PlyBodyReader::ReadVertices(const PlyElement& vertex, const PlyVertexLayout& layout,
                                   PointRecordDecoder& decoder) {
  if (header_.encoding != PlyEncoding::kAscii && !vertex.has_lists()) {
    return ReadBinaryFixed(vertex, layout, decoder);
  }
  return ReadPacked(vertex, layout, decoder);
}

// The common case: fixed-size records decoded straight from the read buffer.
Status PlyBodyReader::ReadBinaryFixed(const PlyElement& vertex, const PlyVertexLayout& layout,
                                      PointRecordDecoder& decoder) {
  const size_t stride = layout.packed_size;
  if (stride > kBatchBytes) {
    return reader_.ErrorAt(vertex.header_offset, "vertex record of " + std::to_string(stride) +
                                                     " bytes is too large", ErrorCode::kUnsupportedFormat);
  }
  const uint64_t batch_points = kBatchBytes / stride;
  std::vector<ColumnView> columns(layout.fields.size());
  for (uint64_t done = 0; done < vertex.count;) {
    const size_t n = static_cast<size_t>(std::min(batch_points, vertex.count - done));
    const uint64_t at = reader_.offset();
    const uint8_t* p = reader_.Take(n * stride);
    if (p == nullptr) return Truncated(vertex, done, at);
    for (size_t j = 0; j < columns.size(); ++j) columns[j] = {p + layout.packed_offsets[j], stride};
    BatchLocation where;
    where.first_index = done;
    where.first_offset = at;
    where.offset_stride = stride;
    if (Status s = decoder.Decode(columns, n, where); !s.ok()) return s;
    done += n;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

// Ascii records, or binary ones with list properties: each record is
// repacked (scalars only) into a scratch batch, then decoded.
Status PlyBodyReader::ReadPacked(const PlyElement& vertex, const PlyVertexLayout& layout,
                                 PointRecordDecoder& decoder) {
  const size_t stride = std::max<size_t>(layout.packed_size, 1);
  const size_t batch_points = static_cast<size_t>(
      std::min<uint64_t>(std::clamp<size_t>(kBatchBytes / stride, 1, kAsciiBatchPoints), vertex.count));
  std::vector<uint8_t> scratch(batch_points * stride);
  std::vector<uint64_t> offsets(batch_points);
  std::vector<ColumnView> columns(layout.fields.size());
  for (size_t j = 0; j < columns.size(); ++j) {
    columns[j] = {scratch.data() + layout.packed_offsets[j], stride};
  }
  const bool ascii = header_.encoding == PlyEncoding::kAscii;
  for (uint64_t done = 0; done < vertex.count;) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(batch_points, vertex.count - done));
    for (size_t i = 0; i < n; ++i) {
      uint8_t* packed = scratch.data() + i * stride;
      offsets[i] = reader_.offset();
      Status s = ascii ? ReadAsciiRecord(vertex, done + i, &layout, packed, offsets[i])
                       : ReadBinaryRecord(vertex, done + i, &layout, packed);
      if (!s.ok()) return s;
    }
    BatchLocation where;
    where.first_index = done;
    where.offsets = std::span<const uint64_t>(offsets.data(), n);
    if (Status s = decoder.Decode(columns, n, where); !s.ok()) return s;
    done += n;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

Status PlyBodyReader::ReadListLength(const PlyElement& element, uint64_t index,
                                     const PlyProperty& p, uint64_t& length) {
  const uint64_t at = reader_.offset();
  const uint8_t* c = reader_.Take(ScalarTypeSize(p.count_type));
  if (c == nullptr) return Truncated(element, index, at);
  if (!DecodeListLength(p.count_type, c, big_endian_, length)) {
    return reader_.ErrorAt(at, RecordName(element, index) + ": list '" + p.name +
                                   "' has a negative length");
  }
  const uint64_t item = ScalarTypeSize(p.type);
  if (length > reader_.remaining() / item) {
    return reader_.ErrorAt(at, RecordName(element, index) + ": list '" + p.name + "' declares " +
                                   std::to_string(length) + " items, more than the file holds");
  }
  return Status::Ok();
}

Status PlyBodyReader::ReadBinaryRecord(const PlyElement& element, uint64_t index,
                                       const PlyVertexLayout* layout, uint8_t* packed) {
  size_t scalar = 0;
  for (const auto& p : element.properties) {
    if (p.is_list) {
      uint64_t length = 0;
      if (Status s = ReadListLength(element, index, p, length); !s.ok()) return s;
      const uint64_t at = reader_.offset();
      if (!reader_.Skip(length * ScalarTypeSize(p.type))) return Truncated(element, index, at);
      continue;
    }
    const size_t size = ScalarTypeSize(p.type);
    const uint64_t at = reader_.offset();
    const uint8_t* v = reader_.Take(size);
    if (v == nullptr) return Truncated(element, index, at);
    if (layout != nullptr) std::copy(v, v + size, packed + layout->packed_offsets[scalar]);
    ++scalar;
  }
  return Status::Ok();
}

Status PlyBodyReader::ReadAsciiRecord(const PlyElement& element, uint64_t index,
                                      const PlyVertexLayout* layout, uint8_t* packed,
                                      uint64_t& line_offset) {
  // Blank lines between records are tolerated.
  do {
    line_offset = reader_.offset();
    if (!reader_.ReadLine(line_)) {
      if (reader_.at_end()) return Truncated(element, index, line_offset);
      return reader_.ErrorAt(line_offset, RecordName(element, index) + ": line longer than 1 MiB");
    }
    SplitAsciiTokens(line_, tokens_);
  } while (tokens_.empty());

  auto bad = [&](const std::string& reason) {
    return reader_.ErrorAt(line_offset, RecordName(element, index) + ": " + reason);
  };
  size_t t = 0;
  size_t scalar = 0;
  uint8_t scratch[8];
  for (const auto& p : element.properties) {
    if (t >= tokens_.size()) {
      return bad("has " + std::to_string(tokens_.size()) + " values, too few for its properties");
    }
    if (p.is_list) {
      uint64_t length = 0;
      if (!ParseAsciiUnsigned(tokens_[t], length)) {
        return bad("list '" + p.name + "' has an invalid length '" + std::string(tokens_[t]) + "'");
      }
      ++t;
      if (length > tokens_.size() - t) {
        return bad("list '" + p.name + "' declares " + std::to_string(length) +
                   " items, but the line holds only " + std::to_string(tokens_.size() - t));
      }
      for (uint64_t k = 0; k < length; ++k, ++t) {
        if (!ParseAsciiValue(tokens_[t], p.type, scratch)) {
          return bad("list '" + p.name + "': '" + std::string(tokens_[t]) + "' is not a " +
                     std::string(PlyTypeName(p.type)));
        }
      }
      continue;
    }
    uint8_t* out = layout != nullptr ? packed + layout->packed_offsets[scalar] : scratch;
    if (!ParseAsciiValue(tokens_[t], p.type, out)) {
      return bad("property '" + p.name + "': '" + std::string(tokens_[t]) + "' is not a " +
                 std::string(PlyTypeName(p.type)));
    }
    ++t;
    ++scalar;
  }
  if (t != tokens_.size()) {
    return bad("has " + std::to_string(tokens_.size()) + " values, the header declares " +
               std::to_string(t));
  }
  return Status::Ok();
}

Status PlyBodyReader::SkipElement(const PlyElement& element) {
  if (element.properties.empty()) return Status::Ok();  // no data at all
  if (header_.encoding != PlyEncoding::kAscii && !element.has_lists()) {
    const uint64_t at = reader_.offset();
    if (!reader_.Skip(element.count * element.MinBinaryRecordSize())) return Truncated(element, 0, at);
    return Status::Ok();
  }
  uint64_t line_offset = 0;
  for (uint64_t i = 0; i < element.count; ++i) {
    Status s = header_.encoding == PlyEncoding::kAscii
                   ? ReadAsciiRecord(element, i, nullptr, nullptr, line_offset)
                   : ReadBinaryRecord(element, i, nullptr, nullptr);
    if (!s.ok()) return s;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

Status PlyBodyReader::CheckEnd() {
  if (header_.encoding != PlyEncoding::kAscii) {
    if (reader_.at_end()) return Status::Ok();
    return reader_.ErrorAt(reader_.offset(), "file has " + std::to_string(reader_.remaining()) +
                                                 " bytes more than the header declares");
  }
  for (;;) {
    const uint64_t at = reader_.offset();
    if (!reader_.ReadLine(line_)) {
      if (reader_.at_end()) return Status::Ok();
      return reader_.ErrorAt(at, "file has more data than the header declares (a long line)");
    }
    if (IsBlank(line_)) continue;
    const PlyElement* vertex = header_.Find("vertex");
    return reader_.ErrorAt(at, "file has more data than the " + std::to_string(vertex ? vertex->count : 0) +
                                   " points the header declares");
  }
}

}  // namespace asbuilt::io
