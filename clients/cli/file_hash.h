// SHA-256 of a local file with a progress line ("hash [###---] ..."): an
// upload sends its digest first so the server can check the bytes, and a
// multi-gigabyte scan takes long enough to hash that it needs feedback.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "clients/cli/progress_bar.h"

namespace asbuilt::cli {

struct FileHash {
  std::string sha256;  // lowercase hex
  uint64_t size = 0;
};

// NOT_FOUND / PERMISSION_DENIED naming the file; INVALID_ARGUMENT for a
// directory or another non-regular file.
grpc::Status HashFile(const std::filesystem::path& path, ProgressMode progress, FileHash* hash);

}  // namespace asbuilt::cli
