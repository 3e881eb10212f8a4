// `asbuilt run reconstruct --in PHOTOS_DIR`: a folder of photos becomes the
// IMAGE_SET dataset the server takes (a tar archive), packed by the client.
// Only the folder's own .jpg/.jpeg files (any case), in name order; no
// sub-folders. A plain POSIX ustar archive, which the server's libarchive
// reader opens (core/image/image_archive.h).
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>

namespace asbuilt::cli {

// Writes `tar` from the JPEGs in `folder`. INVALID_ARGUMENT when the folder
// holds no JPEG or a name is longer than 100 bytes; UNAVAILABLE naming the
// file for a read or write failure.
grpc::Status PackImageFolder(const std::filesystem::path& folder, const std::filesystem::path& tar, size_t* images);

}  // namespace asbuilt::cli
