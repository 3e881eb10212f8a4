// The marker structure of a JPEG file (ITU T.81 / JFIF / Exif): walks the
// segments from SOI to the first start-of-scan, reads the frame size from
// the SOF segment, and checks that an end-of-image marker follows the
// entropy-coded data, so a file cut off in transfer is caught even though
// its headers (all EXIF needs) are intact. No pixel is decoded.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::image {

struct JpegStructure {
  uint32_t width = 0;   // px, from the SOF segment
  uint32_t height = 0;  // px; 0 when the file defines it later (DNL), which is legal
  bool has_exif = false;      // an APP1 segment starting "Exif\0\0"
  uint64_t scan_offset = 0;   // first byte of entropy-coded data
};

// True for bytes starting with the SOI marker and a marker (FF D8 FF).
bool LooksLikeJpeg(std::span<const uint8_t> bytes);

// kInvalidData "<name>: byte <n>: <reason>" for a missing SOI, a segment
// running past the end, no SOF before the scan, or no EOI after it.
Result<JpegStructure> ParseJpegStructure(std::span<const uint8_t> bytes, std::string_view name);

}  // namespace asbuilt::image
