// Variable length records (VLRs, after the header) and extended VLRs (LAS
// 1.4, after the point data). Only the payloads the reader interprets are
// kept (projection, extra bytes, laszip, AsBuilt's own); others are skipped.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/io/base/file_reader.h"
#include "core/io/las/las_header.h"

namespace asbuilt::io::las {

inline constexpr size_t kVlrHeaderSize = 54;
inline constexpr size_t kEvlrHeaderSize = 60;

inline constexpr std::string_view kProjectionUserId = "LASF_Projection";
inline constexpr uint16_t kGeoKeyDirectoryRecord = 34735;
inline constexpr uint16_t kGeoDoubleParamsRecord = 34736;
inline constexpr uint16_t kGeoAsciiParamsRecord = 34737;
inline constexpr uint16_t kWktRecord = 2112;
inline constexpr std::string_view kSpecUserId = "LASF_Spec";
inline constexpr uint16_t kExtraBytesRecord = 4;
// AsBuilt's own VLR: a frame LAS cannot name otherwise ("ENU:...", a local
// frame in feet): "<unit name>\n<crs>".
inline constexpr std::string_view kAsBuiltUserId = "AsBuilt";
inline constexpr uint16_t kAsBuiltFrameRecord = 1;

struct LasVlr {
  std::string user_id;
  uint16_t record_id = 0;
  std::string description;
  std::vector<uint8_t> payload;  // empty when skipped
  uint64_t payload_offset = 0;   // file offset of the payload (for errors)
  bool extended = false;
};

// Whether the reader keeps this record's payload.
bool IsInterpretedVlr(std::string_view user_id, uint16_t record_id);

// Reads header.number_of_vlrs VLRs from header.header_size, returning the
// interpreted ones (IsInterpretedVlr) with payloads. A VLR that runs
// past offset_to_point_data is an error naming its byte.
Result<std::vector<LasVlr>> ReadVlrs(FileReader& reader, const LasHeader& header);

// Reads LAS 1.4 EVLRs; problems there are warnings (points stay readable).
std::vector<LasVlr> ReadEvlrs(FileReader& reader, const LasHeader& header,
                              std::vector<std::string>& warnings);

// Appends the 54-byte VLR header and payload (payload <= 65535 bytes).
void AppendVlr(std::vector<uint8_t>& out, std::string_view user_id, uint16_t record_id,
               std::string_view description, const std::vector<uint8_t>& payload);

const LasVlr* FindVlr(const std::vector<LasVlr>& vlrs, std::string_view user_id,
                      uint16_t record_id);

}  // namespace asbuilt::io::las
