#include "core/io/base/open_reader.h"

#include <algorithm>
#include <filesystem>

namespace asbuilt::io {

Result<std::unique_ptr<FileReader>> OpenForReading(const std::string& path, Progress progress) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  size_t buffer = FileReader::kDefaultBufferSize;
  if (!ec && size < buffer) buffer = std::max<size_t>(static_cast<size_t>(size) + 1, 4096);
  return FileReader::Open(path, std::move(progress), buffer);
}

}  // namespace asbuilt::io
