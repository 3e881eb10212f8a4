#include "clients/cli/file_hash.h"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "clients/cli/local_files.h"
#include "server/storage/sha256.h"

namespace asbuilt::cli {

grpc::Status HashFile(const std::filesystem::path& path, ProgressMode progress, FileHash* hash) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec) return ErrnoStatus("stat", path, ec.value());
  if (!std::filesystem::is_regular_file(status)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("{}: not a regular file", path.string()));
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return ErrnoStatus("open", path, errno);
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return ErrnoStatus("stat", path, ec.value());

  ProgressLine line(ProgressEnabled(progress));
  const auto started = std::chrono::steady_clock::now();
  storage::Sha256 hasher;
  std::vector<char> buffer(1 << 20);
  uint64_t done = 0;
  while (true) {
    const size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get());
    if (n > 0) {
      hasher.Update(buffer.data(), n);
      done += n;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      line.Show(FormatTransferLine("hash  ", done, size, 0, elapsed));
    }
    if (n < buffer.size()) break;
  }
  if (std::ferror(file.get())) return ErrnoStatus("read", path, errno);
  line.Clear();
  hash->sha256 = hasher.FinishHex();
  hash->size = done;
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
