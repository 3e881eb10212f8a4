#include "core/io/las/las_vlr.h"

#include <algorithm>
#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/las/las_laz.h"

namespace asbuilt::io::las {

namespace {

std::string FixedString(const uint8_t* p, size_t n) {
  size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

// EVLR payloads we keep are text or small tables; a larger one is skipped.
constexpr uint64_t kMaxKeptEvlrPayload = uint64_t{64} << 20;

}  // namespace

bool IsInterpretedVlr(std::string_view user_id, uint16_t record_id) {
  if (user_id == kProjectionUserId) return true;
  if (user_id == kSpecUserId) return record_id == kExtraBytesRecord;
  if (user_id == kAsBuiltUserId) return record_id == kAsBuiltFrameRecord;
  return IsLaszipVlr(user_id, record_id);
}

Result<std::vector<LasVlr>> ReadVlrs(FileReader& reader, const LasHeader& header) {
  std::vector<LasVlr> vlrs;
  if (!reader.Seek(header.header_size)) {
    return reader.ErrorAt(header.header_size, "cannot seek to the first VLR");
  }
  const uint64_t end = header.offset_to_point_data;
  for (uint32_t i = 0; i < header.number_of_vlrs; ++i) {
    const uint64_t at = reader.offset();
    if (at + kVlrHeaderSize > end) {
      return reader.ErrorAt(at, "VLR " + std::to_string(i + 1) + " of " +
                                    std::to_string(header.number_of_vlrs) +
                                    " would start inside the point data at byte " +
                                    std::to_string(end) + " (the VLR count lies)");
    }
    const uint8_t* h = reader.Take(kVlrHeaderSize);
    if (h == nullptr) return reader.ErrorAt(at, "truncated VLR header");
    LasVlr vlr;
    vlr.user_id = FixedString(h + 2, 16);
    vlr.record_id = LoadLE<uint16_t>(h + 18);
    const uint16_t length = LoadLE<uint16_t>(h + 20);
    vlr.description = FixedString(h + 22, 32);
    vlr.payload_offset = at + kVlrHeaderSize;
    if (vlr.payload_offset + length > end) {
      return reader.ErrorAt(at, "VLR \"" + vlr.user_id + "\" " + std::to_string(vlr.record_id) +
                                    " of " + std::to_string(length) +
                                    " bytes runs past the start of point data at byte " +
                                    std::to_string(end));
    }
    if (IsInterpretedVlr(vlr.user_id, vlr.record_id)) {
      vlr.payload.resize(length);
      if (!reader.Read(vlr.payload.data(), length)) {
        return reader.ErrorAt(vlr.payload_offset, "truncated VLR payload");
      }
    } else if (!reader.Skip(length)) {
      return reader.ErrorAt(vlr.payload_offset, "truncated VLR payload");
    }
    // Only interpreted VLRs are kept, so a file of millions of VLRs costs no memory.
    if (IsInterpretedVlr(vlr.user_id, vlr.record_id)) vlrs.push_back(std::move(vlr));
  }
  return vlrs;
}

std::vector<LasVlr> ReadEvlrs(FileReader& reader, const LasHeader& header,
                              std::vector<std::string>& warnings) {
  std::vector<LasVlr> evlrs;
  if (header.version_minor < 4 || header.evlr_count == 0) return evlrs;
  const uint64_t points_end =
      header.offset_to_point_data + header.point_count() * header.record_length;
  if (header.evlr_start < points_end || header.evlr_start >= reader.size() ||
      !reader.Seek(header.evlr_start)) {
    warnings.push_back("byte 235: start of the first EVLR (" + std::to_string(header.evlr_start) +
                       ") is not after the point data inside the file; EVLRs ignored");
    return evlrs;
  }
  for (uint32_t i = 0; i < header.evlr_count; ++i) {
    const uint64_t at = reader.offset();
    const uint8_t* h = reader.Take(kEvlrHeaderSize);
    if (h == nullptr) {
      warnings.push_back("byte " + std::to_string(at) + ": EVLR " + std::to_string(i + 1) +
                         " is truncated; it and later EVLRs ignored");
      break;
    }
    LasVlr vlr;
    vlr.extended = true;
    vlr.user_id = FixedString(h + 2, 16);
    vlr.record_id = LoadLE<uint16_t>(h + 18);
    const uint64_t length = LoadLE<uint64_t>(h + 20);
    vlr.description = FixedString(h + 28, 32);
    vlr.payload_offset = at + kEvlrHeaderSize;
    if (length > reader.size() - vlr.payload_offset) {
      warnings.push_back("byte " + std::to_string(at) + ": EVLR \"" + vlr.user_id + "\" of " +
                         std::to_string(length) + " bytes runs past the end of the file; ignored");
      break;
    }
    if (IsInterpretedVlr(vlr.user_id, vlr.record_id) && length <= kMaxKeptEvlrPayload) {
      vlr.payload.resize(length);
      if (!reader.Read(vlr.payload.data(), length)) break;
      evlrs.push_back(std::move(vlr));
    } else if (!reader.Skip(length)) {
      break;
    }
  }
  return evlrs;
}

void AppendVlr(std::vector<uint8_t>& out, std::string_view user_id, uint16_t record_id,
               std::string_view description, const std::vector<uint8_t>& payload) {
  uint8_t h[kVlrHeaderSize] = {};
  std::memcpy(h + 2, user_id.data(), std::min<size_t>(16, user_id.size()));
  StoreLE<uint16_t>(h + 18, record_id);
  StoreLE<uint16_t>(h + 20, static_cast<uint16_t>(payload.size()));
  std::memcpy(h + 22, description.data(), std::min<size_t>(32, description.size()));
  out.insert(out.end(), h, h + kVlrHeaderSize);
  out.insert(out.end(), payload.begin(), payload.end());
}

const LasVlr* FindVlr(const std::vector<LasVlr>& vlrs, std::string_view user_id,
                      uint16_t record_id) {
  for (const auto& v : vlrs) {
    if (v.user_id == user_id && v.record_id == record_id) return &v;
  }
  return nullptr;
}

}  // namespace asbuilt::io::las
