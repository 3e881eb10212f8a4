#include "core/reconstruction/jpeg_decoder.h"

#include <fmt/format.h>

#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <vector>

// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

namespace asbuilt::reconstruction {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
  bool warned = false;
};

[[noreturn]] void OnError(j_common_ptr info) {
  auto* errors = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->jump, 1);
}

// libjpeg "warns" about a file cut short and then fills the rest with grey;
// for a reconstruction that is a corrupt image, not a warning.
void OnMessage(j_common_ptr info, int level) {
  auto* errors = reinterpret_cast<ErrorManager*>(info->err);
  if (level < 0 && !errors->warned) {
    errors->warned = true;
    (*info->err->format_message)(info, errors->message);
  }
}

Result<std::vector<uint8_t>> ReadBytes(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return MakeError(ErrorCode::kNotFound, fmt::format("{}: no such image", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return MakeError(ErrorCode::kIoError, fmt::format("{}: read failed", file.string()));
  return bytes;
}

// libjpeg reports errors by longjmp: this frame holds no object with a
// destructor, and writes only through `out` (memory the caller owns), so
// the jump leaves nothing half-destroyed. True on success.
bool Decode(const std::vector<uint8_t>& bytes, int min_long_side, ErrorManager& errors, RgbImage* out) {
  jpeg_decompress_struct info{};
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = OnError;
  errors.base.emit_message = OnMessage;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_RGB;
  const int long_side = static_cast<int>(std::max(info.image_width, info.image_height));
  unsigned denom = 1;
  while (min_long_side > 0 && denom < 8 && long_side / static_cast<int>(denom * 2) >= min_long_side) denom *= 2;
  info.scale_num = 1;
  info.scale_denom = denom;
  jpeg_start_decompress(&info);
  out->width = static_cast<int>(info.output_width);
  out->height = static_cast<int>(info.output_height);
  out->pixels.resize(static_cast<size_t>(out->width) * out->height * 3);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = out->pixels.data() + static_cast<size_t>(info.output_scanline) * out->width * 3;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return !errors.warned;
}

}  // namespace

Result<RgbImage> DecodeJpegFile(const std::filesystem::path& file, int min_long_side) {
  auto bytes = ReadBytes(file);
  if (!bytes.ok()) return bytes.error();
  ErrorManager errors;
  RgbImage image;
  if (!Decode(*bytes, min_long_side, errors, &image)) {
    return MakeError(ErrorCode::kInvalidData, fmt::format("{}: corrupt JPEG: {}", file.string(), errors.message));
  }
  return image;
}

}  // namespace asbuilt::reconstruction
