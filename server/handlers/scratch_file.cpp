#include "server/handlers/scratch_file.h"

#include <string>
#include <system_error>

namespace asbuilt::handlers {

ScratchFile::ScratchFile(const storage::BlobStore& blobs, std::string_view job_id, std::string_view name)
    : path_(blobs.directory().tmp_dir() / (std::string(job_id) + "-" + std::string(name))) {}

ScratchFile::~ScratchFile() {
  std::error_code ignored;  // already gone (never written) is fine
  std::filesystem::remove(path_, ignored);
}

}  // namespace asbuilt::handlers
