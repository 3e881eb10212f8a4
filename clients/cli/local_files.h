// Small file helpers whose errors are CLI statuses naming the file.
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>
#include <string>

namespace asbuilt::cli {

// NOT_FOUND when missing, PERMISSION_DENIED / UNKNOWN otherwise, naming the file.
grpc::Status ReadTextFile(const std::filesystem::path& path, std::string* text);

// Writes `bytes` to a temporary file beside `path`, fsyncs it and renames it
// over `path`, so a reader sees the old or the new file, never a half one.
grpc::Status WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

// A status from errno for an operation on `path` ("open", "write").
grpc::Status ErrnoStatus(std::string_view operation, const std::filesystem::path& path, int error_number);

}  // namespace asbuilt::cli
