#include "core/synth/jpeg_exif_writer.h"

// libjpeg's headers need size_t and FILE declared first.
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <csetjmp>
#include <jpeglib.h>

#include "core/io/base/file_writer.h"

namespace asbuilt::synth {

namespace {

constexpr size_t kMaxApp1Payload = 65533;

// libjpeg reports fatal errors through error_exit, which must not return:
// jump back to the encoder (no C++ object with a destructor lives between
// setjmp and the jump).
struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void OnError(j_common_ptr info) {
  auto* manager = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, manager->message);
  std::longjmp(manager->jump, 1);
}

// Plain C-style encoder: returns false with manager.message on failure.
// The output buffer is malloc'ed by libjpeg; the caller frees it.
bool Compress(const JpegImage& image, ErrorManager& manager, unsigned char** buffer, unsigned long* size) {
  jpeg_compress_struct info;
  info.err = jpeg_std_error(&manager.base);
  manager.base.error_exit = OnError;
  if (setjmp(manager.jump)) {
    jpeg_destroy_compress(&info);
    return false;
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, buffer, size);
  info.image_width = static_cast<JDIMENSION>(image.width);
  info.image_height = static_cast<JDIMENSION>(image.height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, image.quality, TRUE);
  info.optimize_coding = TRUE;
  info.write_JFIF_header = FALSE;  // the EXIF APP1 comes first, as Exif files have it
  jpeg_start_compress(&info, TRUE);
  for (const auto& segment : image.app1_segments) {
    jpeg_write_marker(&info, JPEG_APP0 + 1, segment.data(), static_cast<unsigned int>(segment.size()));
  }
  const size_t stride = static_cast<size_t>(image.width) * 3;
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<JSAMPLE*>(image.rgb.data() + info.next_scanline * stride);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  return true;
}

}  // namespace

Result<std::vector<uint8_t>> EncodeJpeg(const JpegImage& image) {
  if (image.width < 1 || image.height < 1 || image.width > 65500 || image.height > 65500) {
    return MakeError(ErrorCode::kInvalidArgument, "jpeg: image size must be in [1, 65500]");
  }
  if (image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return MakeError(ErrorCode::kInvalidArgument, "jpeg: " + std::to_string(image.rgb.size()) +
                                                      " bytes of pixels for a " + std::to_string(image.width) +
                                                      " x " + std::to_string(image.height) + " RGB image");
  }
  if (image.quality < 1 || image.quality > 100) {
    return MakeError(ErrorCode::kInvalidArgument, "jpeg: quality must be in [1, 100]");
  }
  for (const auto& segment : image.app1_segments) {
    if (segment.size() > kMaxApp1Payload) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "jpeg: APP1 payload of " + std::to_string(segment.size()) + " bytes (at most 65533)");
    }
  }
  ErrorManager manager{};
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = Compress(image, manager, &buffer, &size);
  std::vector<uint8_t> out;
  if (ok) out.assign(buffer, buffer + size);
  std::free(buffer);
  if (!ok) return MakeError(ErrorCode::kInternal, std::string("jpeg: libjpeg: ") + manager.message);
  return out;
}

Status WriteJpegFile(const JpegImage& image, const std::string& path) {
  auto bytes = EncodeJpeg(image);
  if (!bytes.ok()) return bytes.error();
  auto writer = io::FileWriter::Create(path);
  if (!writer.ok()) return writer.error();
  (*writer)->Write(bytes->data(), bytes->size());
  return (*writer)->Commit();
}

}  // namespace asbuilt::synth
