// A file a handler writes before storing it as an artifact, in the data
// directory's tmp/ (same file system as the blobs; emptied when the server
// opens the directory, so a crash leaves nothing behind for long). Removed
// when the ScratchFile goes out of scope, on every path out of the handler.
#pragma once

#include <filesystem>
#include <string_view>

#include "server/storage/blob_store.h"

namespace asbuilt::handlers {

class ScratchFile {
 public:
  // tmp/<job id>-<name>; `name` is the handler's own constant, never a
  // client string (it only needs its extension to pick the writer).
  ScratchFile(const storage::BlobStore& blobs, std::string_view job_id, std::string_view name);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace asbuilt::handlers
