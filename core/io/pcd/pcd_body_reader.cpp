#include "core/io/pcd/pcd_body_reader.h"

#include <algorithm>
#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/pcd/lzf.h"
#include "core/io/base/ascii_values.h"

namespace asbuilt::io {
namespace {

constexpr size_t kBatchBytes = size_t{1} << 20;
constexpr size_t kAsciiBatchPoints = 4096;
constexpr const char* kStage = "read pcd";
constexpr uint64_t kMaxZeroPadding = uint64_t{1} << 16;

}  // namespace

Status PcdBodyReader::Read() {
  switch (header_.data) {
    case PcdData::kBinary: return ReadBinary();
    case PcdData::kBinaryCompressed: return ReadCompressed();
    case PcdData::kAscii: return ReadAscii();
  }
  return Status::Ok();
}

Status PcdBodyReader::CheckDeclaredSize() const {
  const uint64_t available = reader_.size() - header_.data_offset;
  uint64_t per_point = 0;
  switch (header_.data) {
    case PcdData::kBinary: per_point = header_.point_size; break;
    case PcdData::kAscii: per_point = 2 * uint64_t{header_.value_count()}; break;  // "0 0 0\n"
    case PcdData::kBinaryCompressed: return Status::Ok();  // checked against the block sizes
  }
  if (per_point != 0 && header_.points > (available + 1) / per_point) {
    return reader_.ErrorAt(header_.data_offset,
                           "the header declares " + std::to_string(header_.points) +
                               " points of at least " + std::to_string(per_point) +
                               " bytes, but only " + std::to_string(available) +
                               " bytes of data follow the header");
  }
  return Status::Ok();
}

Status PcdBodyReader::ReadBinary() {
  const size_t stride = header_.point_size;
  const uint64_t batch_points = std::max<size_t>(1, kBatchBytes / stride);
  for (uint64_t done = 0; done < header_.points;) {
    const size_t n = static_cast<size_t>(std::min(batch_points, header_.points - done));
    const uint64_t at = reader_.offset();
    const uint8_t* p = reader_.Take(n * stride);
    if (p == nullptr) return reader_.ErrorAt(at, "file is truncated: it ends in point " + std::to_string(done));
    const auto columns = RecordColumns(p);
    BatchLocation where;
    where.first_index = done;
    where.first_offset = at;
    where.offset_stride = stride;
    if (Status s = decoder_.Decode(columns, n, where); !s.ok()) return s;
    done += n;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

// PCL's layout: uint32 compressed size, uint32 uncompressed size, then the
// LZF stream of the data stored field after field (all x, then all y, ...).
Status PcdBodyReader::ReadCompressed() {
  const uint64_t at = reader_.offset();
  uint8_t sizes[8];
  if (!reader_.Read(sizes, 8)) return reader_.ErrorAt(at, "file is truncated: no binary_compressed size words");
  const uint32_t compressed = LoadLE<uint32_t>(sizes);
  const uint32_t uncompressed = LoadLE<uint32_t>(sizes + 4);
  const uint64_t expected = header_.points * uint64_t{header_.point_size};
  if (header_.points > UINT32_MAX || uncompressed != expected) {
    return reader_.ErrorAt(at + 4, "binary_compressed data declare " + std::to_string(uncompressed) +
                                       " uncompressed bytes, but " + std::to_string(header_.points) +
                                       " points of " + std::to_string(header_.point_size) +
                                       " bytes need " + std::to_string(expected));
  }
  if (compressed > reader_.remaining()) {
    return reader_.ErrorAt(at, "file is truncated: binary_compressed data declare " +
                                   std::to_string(compressed) + " bytes, " +
                                   std::to_string(reader_.remaining()) + " follow");
  }
  if (uint64_t{uncompressed} > kLzfMaxExpansion * compressed) {
    return reader_.ErrorAt(at, "binary_compressed data cannot expand from " + std::to_string(compressed) +
                                   " to " + std::to_string(uncompressed) + " bytes");
  }
  std::vector<uint8_t> packed(compressed);
  if (!reader_.Read(packed.data(), packed.size())) {
    return reader_.ErrorAt(at + 8, "file is truncated inside the binary_compressed data");
  }
  std::vector<uint8_t> data(uncompressed);
  decoder_.Reserve(static_cast<size_t>(header_.points));  // bounded by the LZF expansion limit
  const LzfDecodeResult r = LzfDecompress(packed, data);
  if (!r.ok) return reader_.ErrorAt(at + 8 + r.input_offset, "corrupt binary_compressed data: " + r.reason);
  if (!reader_.ReportProgress(kStage)) return Cancelled();

  // Field f's column starts at points * offset(f); its elements are size*count apart.
  const size_t batch = 65536;
  std::vector<ColumnView> columns(layout_.slots.size());
  for (uint64_t done = 0; done < header_.points; done += batch) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(batch, header_.points - done));
    for (size_t j = 0; j < columns.size(); ++j) {
      const PcdSlot& s = layout_.slots[j];
      const PcdField& f = header_.fields[s.field_index];
      const size_t stride = f.size * f.count;
      columns[j] = {data.data() + header_.points * f.offset + s.element * f.size + done * stride, stride};
    }
    BatchLocation where;  // points inside compressed data have no byte offset of their own
    where.first_index = done;
    where.first_offset = at;
    if (Status s = decoder_.Decode(columns, n, where); !s.ok()) return s;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

Status PcdBodyReader::ParseAsciiLine(uint64_t index, uint64_t at, uint8_t* record) {
  const size_t expected = header_.value_count();
  if (tokens_.size() != expected) {
    return reader_.ErrorAt(at, "point " + std::to_string(index) + ": line has " +
                                   std::to_string(tokens_.size()) + " values, the header declares " +
                                   std::to_string(expected));
  }
  for (const auto& s : layout_.slots) {
    const std::string_view token = tokens_[s.value_index];
    uint8_t* out = record + s.record_offset;
    bool ok = false;
    uint64_t bits = 0;
    if (s.field.target == PointTarget::kPackedRgb && s.field.type == ScalarType::kFloat32 &&
        ParseAsciiUnsigned(token, bits) && bits <= UINT32_MAX) {
      // PCL writes a float rgb as the integer of its bits.
      const auto v = static_cast<uint32_t>(bits);
      std::memcpy(out, &v, 4);
      ok = true;
    } else {
      ok = ParseAsciiValue(token, s.field.type, out);
    }
    if (!ok) {
      const PcdField& f = header_.fields[s.field_index];
      return reader_.ErrorAt(at, "point " + std::to_string(index) + ": field '" + f.name + "': '" +
                                     std::string(token) + "' is not a valid " + std::string(1, f.type) +
                                     " " + std::to_string(f.size) + " value");
    }
  }
  return Status::Ok();
}

Status PcdBodyReader::ReadAscii() {
  const size_t stride = std::max<size_t>(header_.point_size, 1);
  const size_t batch_points = static_cast<size_t>(
      std::min<uint64_t>(std::clamp<size_t>(kBatchBytes / stride, 1, kAsciiBatchPoints), header_.points));
  std::vector<uint8_t> scratch(batch_points * stride);
  std::vector<uint64_t> offsets(batch_points);
  const auto columns = RecordColumns(scratch.data());
  for (uint64_t done = 0; done < header_.points;) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(batch_points, header_.points - done));
    for (size_t i = 0; i < n; ++i) {
      do {
        offsets[i] = reader_.offset();
        if (!reader_.ReadLine(line_)) {
          if (reader_.at_end()) {
            return reader_.ErrorAt(offsets[i], "file is truncated: it ends at point " +
                                                   std::to_string(done + i) + " of " +
                                                   std::to_string(header_.points));
          }
          return reader_.ErrorAt(offsets[i], "point " + std::to_string(done + i) + ": line longer than 1 MiB");
        }
        SplitAsciiTokens(line_, tokens_);
      } while (tokens_.empty());
      if (Status s = ParseAsciiLine(done + i, offsets[i], scratch.data() + i * stride); !s.ok()) return s;
    }
    BatchLocation where;
    where.first_index = done;
    where.offsets = std::span<const uint64_t>(offsets.data(), n);
    if (Status s = decoder_.Decode(columns, n, where); !s.ok()) return s;
    done += n;
    if (!reader_.ReportProgress(kStage)) return Cancelled();
  }
  return Status::Ok();
}

Status PcdBodyReader::CheckEnd() {
  if (header_.data != PcdData::kAscii) {
    // PCL's writer pads binary files with zeros (a few KiB, up to its mapping
    // size): accept a zero tail, reject anything else as garbage.
    const uint64_t at = reader_.offset();
    const uint64_t tail = reader_.remaining();
    bool zeros = tail <= kMaxZeroPadding;
    for (uint64_t left = tail; zeros && left > 0;) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(left, 4096));
      const uint8_t* p = reader_.Take(n);
      zeros = p != nullptr && std::all_of(p, p + n, [](uint8_t b) { return b == 0; });
      left -= n;
    }
    if (zeros) return Status::Ok();
    return reader_.ErrorAt(at, "file has " + std::to_string(tail) +
                                   " bytes more than the header declares (and not PCL's zero padding)");
  }
  for (;;) {
    const uint64_t at = reader_.offset();
    if (!reader_.ReadLine(line_)) {
      if (reader_.at_end()) return Status::Ok();
      return reader_.ErrorAt(at, "file has more data than the header declares (a long line)");
    }
    if (IsBlank(line_)) continue;
    return reader_.ErrorAt(at, "file has more data than the " + std::to_string(header_.points) +
                                   " points the header declares");
  }
}

}  // namespace asbuilt::io
