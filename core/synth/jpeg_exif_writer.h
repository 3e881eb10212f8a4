// Encodes an 8-bit RGB image as a baseline JPEG (libjpeg, 4:2:0, optimised
// Huffman tables) with APP1 segments (EXIF, XMP: exif_block_writer.h)
// right after SOI, where EXIF readers look for them. libjpeg stays in the
// .cpp file.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::synth {

struct JpegImage {
  int width = 0, height = 0;
  std::span<const uint8_t> rgb;  // width * height * 3 bytes, top row first
  int quality = 92;              // [1, 100]
  // APP1 payloads, written in order (each at most 65533 bytes).
  std::vector<std::vector<uint8_t>> app1_segments;
};

// kInvalidArgument for a size that does not match the pixels, a quality
// out of range, an APP1 payload too large; kInternal if libjpeg fails.
Result<std::vector<uint8_t>> EncodeJpeg(const JpegImage& image);
// The same, written atomically to `path`; kIoError naming the path.
Status WriteJpegFile(const JpegImage& image, const std::string& path);

}  // namespace asbuilt::synth
