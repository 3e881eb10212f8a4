// The folder a reconstruct job works in: tmp/<job id>-reconstruct in the
// data directory (emptied when the server opens it, so a crash leaves
// nothing for long), with the photos extracted from the image set's archive
// under photos/ and COLMAP's files under colmap/. Removed with everything
// in it when the job ends, on every path out of the handler.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "server/storage/blob_store.h"

namespace asbuilt::handlers {

class ReconstructWorkspace {
 public:
  ReconstructWorkspace(const storage::BlobStore& blobs, std::string_view job_id);
  ~ReconstructWorkspace();
  ReconstructWorkspace(const ReconstructWorkspace&) = delete;
  ReconstructWorkspace& operator=(const ReconstructWorkspace&) = delete;

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path photos() const { return root_ / "photos"; }
  std::filesystem::path colmap() const { return root_ / "colmap"; }

  struct Photos {
    std::vector<std::filesystem::path> jpegs;  // in archive order
    std::vector<std::string> skipped;          // "<member>: <reason>"
  };
  // Extracts the archive's JPEG photos (other image types are listed as
  // skipped: the dense stage decodes JPEG only). kInvalidData naming the
  // archive when it holds no JPEG; the archive reader's errors otherwise.
  Result<Photos> ExtractPhotos(const std::filesystem::path& archive, std::string_view archive_name,
                               const Progress& progress) const;

  // `message` with the workspace's paths replaced by what the user knows
  // them as (archive member names), so errors do not show server paths.
  std::string Scrub(std::string message) const;

 private:
  std::filesystem::path root_;
};

}  // namespace asbuilt::handlers
