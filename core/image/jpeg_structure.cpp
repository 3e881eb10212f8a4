#include "core/image/jpeg_structure.h"

#include <cstring>
#include <string>

namespace asbuilt::image {

namespace {

constexpr uint8_t kSoi = 0xD8, kEoi = 0xD9, kSos = 0xDA, kApp1 = 0xE1;

Error JpegError(std::string_view name, uint64_t at, std::string_view reason) {
  std::string message(name);
  message += ": byte " + std::to_string(at) + ": ";
  message += reason;
  return MakeError(ErrorCode::kInvalidData, std::move(message));
}

uint16_t ReadBe16(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint16_t>((b[at] << 8) | b[at + 1]);
}

// Start-of-frame markers: C0-CF except DHT (C4), JPG (C8) and DAC (CC).
bool IsSof(uint8_t marker) {
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

// Markers without a length field: TEM and RST0-7.
bool IsStandalone(uint8_t marker) { return marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7); }

// In entropy-coded data a 0xFF byte is always followed by 0x00 (stuffing) or
// a marker, so FF D9 there can only be the end of the image.
bool HasEoiAfter(std::span<const uint8_t> bytes, size_t from) {
  const uint8_t* data = bytes.data();
  size_t pos = from;
  while (pos + 1 < bytes.size()) {
    const void* hit = std::memchr(data + pos, 0xFF, bytes.size() - pos - 1);
    if (hit == nullptr) return false;
    pos = static_cast<size_t>(static_cast<const uint8_t*>(hit) - data);
    if (data[pos + 1] == kEoi) return true;
    ++pos;
  }
  return false;
}

}  // namespace

bool LooksLikeJpeg(std::span<const uint8_t> bytes) {
  return bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == kSoi && bytes[2] == 0xFF;
}

Result<JpegStructure> ParseJpegStructure(std::span<const uint8_t> bytes, std::string_view name) {
  if (bytes.empty()) return JpegError(name, 0, "file is empty");
  if (!LooksLikeJpeg(bytes)) return JpegError(name, 0, "not a JPEG (no start-of-image marker FF D8)");
  JpegStructure out;
  bool have_frame = false;
  size_t pos = 2;
  while (true) {
    if (pos >= bytes.size()) return JpegError(name, pos, "truncated: the file ends before the image data");
    if (bytes[pos] != 0xFF) return JpegError(name, pos, "expected a marker (0xFF)");
    while (pos < bytes.size() && bytes[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= bytes.size()) return JpegError(name, pos, "truncated: the file ends in a marker");
    const uint8_t marker = bytes[pos];
    const size_t marker_at = pos - 1;
    ++pos;
    if (IsStandalone(marker)) continue;
    if (marker == kEoi || marker == kSoi) {
      return JpegError(name, marker_at, "unexpected SOI/EOI marker before the image data");
    }
    if (pos + 2 > bytes.size()) return JpegError(name, marker_at, "truncated: segment length missing");
    const uint16_t length = ReadBe16(bytes, pos);
    if (length < 2) return JpegError(name, pos, "segment length below 2");
    if (pos + length > bytes.size()) {
      return JpegError(name, marker_at, "truncated: a segment runs past the end of the file");
    }
    const std::span<const uint8_t> body = bytes.subspan(pos + 2, length - 2u);
    if (marker == kApp1 && body.size() >= 6 && std::memcmp(body.data(), "Exif\0\0", 6) == 0) {
      out.has_exif = true;
    }
    if (IsSof(marker) && !have_frame) {
      if (body.size() < 6) return JpegError(name, pos, "frame header (SOF) too short");
      out.height = ReadBe16(body, 1);
      out.width = ReadBe16(body, 3);
      if (out.width == 0) return JpegError(name, pos, "frame header (SOF) with zero width");
      have_frame = true;
    }
    pos += length;
    if (marker == kSos) {
      if (!have_frame) return JpegError(name, marker_at, "start of scan before any frame header (SOF)");
      out.scan_offset = pos;
      if (!HasEoiAfter(bytes, pos)) {
        return JpegError(name, bytes.size(),
                         "truncated: no end-of-image marker (FF D9) after the image data");
      }
      return out;
    }
  }
}

}  // namespace asbuilt::image
