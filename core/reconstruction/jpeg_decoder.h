// JPEG -> 8-bit RGB with libjpeg (libjpeg-turbo on Debian), optionally
// decoded at 1/2, 1/4 or 1/8 size by the decoder itself (much cheaper than
// decoding a 20-megapixel photo and shrinking it). libjpeg stays in the .cpp.
#pragma once

#include <filesystem>

#include "core/common/error.h"
#include "core/reconstruction/raster_image.h"

namespace asbuilt::reconstruction {

// The largest libjpeg scale 1/1, 1/2, 1/4, 1/8 whose longer side is still
// >= min_long_side (0 = full size). kNotFound / kIoError when the file
// cannot be read; kInvalidData "<file>: <libjpeg's reason>" for a corrupt
// or truncated JPEG.
Result<RgbImage> DecodeJpegFile(const std::filesystem::path& file, int min_long_side = 0);

}  // namespace asbuilt::reconstruction
