#include "server/handlers/reconstruct_workspace.h"

#include <fmt/format.h>

#include <system_error>

#include "core/image/image_archive.h"

namespace asbuilt::handlers {

ReconstructWorkspace::ReconstructWorkspace(const storage::BlobStore& blobs, std::string_view job_id)
    : root_(blobs.directory().tmp_dir() / (std::string(job_id) + "-reconstruct")) {}

ReconstructWorkspace::~ReconstructWorkspace() {
  std::error_code ignored;
  std::filesystem::remove_all(root_, ignored);
}

Result<ReconstructWorkspace::Photos> ReconstructWorkspace::ExtractPhotos(const std::filesystem::path& archive,
                                                                          std::string_view archive_name,
                                                                          const Progress& progress) const {
  auto extracted = image::ExtractImages(archive, photos(), {}, progress);
  if (!extracted.ok()) {
    return MakeError(extracted.error().code, Scrub(fmt::format("{}: {}", archive_name, extracted.error().message)));
  }
  Photos out;
  out.skipped = extracted->skipped;
  for (const image::ExtractedImage& e : extracted->images) {
    if (image::IsJpegName(e.member_name)) {
      out.jpegs.push_back(e.path);
    } else {
      out.skipped.push_back(e.member_name + ": not a JPEG (the reconstruction reads JPEG photos only)");
    }
  }
  if (out.jpegs.empty()) {
    return MakeError(ErrorCode::kInvalidData, fmt::format("no JPEG images in archive {}", archive_name));
  }
  return out;
}

std::string ReconstructWorkspace::Scrub(std::string message) const {
  for (const std::string& prefix : {photos().string() + "/", colmap().string() + "/", root_.string() + "/"}) {
    for (size_t at = message.find(prefix); at != std::string::npos; at = message.find(prefix, at)) {
      message.replace(at, prefix.size(), "");
    }
  }
  return message;
}

}  // namespace asbuilt::handlers
