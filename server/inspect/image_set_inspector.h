// DatasetMetadata of an image set: a tar, tar.gz or zip archive of photos.
// Every member whose name ends .jpg/.jpeg/.png/.tif/.tiff (any case) is read
// (one at a time, at most image::kMaxImageBytes) and its EXIF parsed:
// image count, how many carry a GPS position, the size of the first image
// (0 x 0 when sizes differ), the distinct cameras ("Make Model") and the
// members without GPS (first 100). Hidden and AppleDouble members
// ("__MACOSX/", "._x.jpg") are not images and are skipped, as is anything
// that is not a regular file.
//
// Errors: an archive without images is kInvalidData ("no JPEG images in
// archive ..."); a broken archive or image is kInvalidData naming the
// archive and the member.
#pragma once

#include <cstddef>
#include <filesystem>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::v1 {
class DatasetMetadata;
}

namespace asbuilt::inspect {

inline constexpr size_t kMaxListedImagesWithoutGps = 100;

Result<v1::DatasetMetadata> InspectImageSet(const std::filesystem::path& file,
                                            const Progress& progress = {});

}  // namespace asbuilt::inspect
