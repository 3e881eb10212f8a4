#include "server/jobs/job_handler.h"

#include <spdlog/spdlog.h>

#include "server/storage/safe_names.h"

namespace asbuilt::jobs {
namespace {

constexpr size_t kMaxTypeBytes = 64;
constexpr size_t kMaxMediaTypeBytes = 255;

bool IsTypeName(std::string_view type) {
  if (type.empty() || type.size() > kMaxTypeBytes) return false;
  for (char ch : type) {
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  }
  return true;
}

// Writes progress to the store. A failed write does not stop the job (the
// work is still worth finishing); a job that is no longer running (someone
// else finished it) stops as if cancelled.
ProgressCallback StoreProgress(storage::MetadataStore& store, std::string job_id, std::shared_ptr<std::atomic<bool>> cancel_seen,
                               std::function<bool()> stopping) {
  return [&store, job_id = std::move(job_id), cancel_seen = std::move(cancel_seen),
          stopping = std::move(stopping)](std::string_view stage, double fraction) {
    auto cancel = store.UpdateJobProgress(job_id, stage, fraction);
    if (!cancel.ok()) {
      if (cancel.error().code == ErrorCode::kFailedPrecondition) {
        *cancel_seen = true;
        return false;
      }
      spdlog::warn("job {}: progress not recorded: {}", job_id, cancel.error().ToString());
    } else if (*cancel) {
      *cancel_seen = true;
      return false;
    }
    return !(stopping && stopping());
  };
}

}  // namespace

JobContext::JobContext(storage::MetadataStore& store, storage::BlobStore& blobs, storage::JobRecord job, int threads,
                       std::chrono::milliseconds progress_interval, std::function<bool()> stopping)
    : store_(store),
      blobs_(blobs),
      job_(std::move(job)),
      threads_(threads),
      cancel_seen_(std::make_shared<std::atomic<bool>>(false)),
      progress_(StoreProgress(store, job_.id, cancel_seen_, std::move(stopping)), progress_interval) {}

Status JobContext::AddMessage(storage::MessageLevel level, std::string_view text) {
  auto seq = store_.AppendJobMessage(job_.id, level, text);
  if (!seq.ok()) return seq.error();
  return Status::Ok();
}

Status JobContext::CheckArtifactFields(std::string_view name, std::string_view media_type) const {
  if (auto st = storage::ValidateArtifactName(name, "artifact.name"); !st.ok()) return st;
  if (media_type.empty() || media_type.size() > kMaxMediaTypeBytes ||
      media_type.find_first_of(" \t\r\n") != std::string_view::npos) {
    return MakeError(ErrorCode::kInvalidArgument, "artifact.media_type: must be 1..255 bytes without white space");
  }
  return Status::Ok();
}

Result<storage::ArtifactRecord> JobContext::Record(std::string_view name, std::string_view media_type,
                                                   const storage::BlobInfo& blob) {
  storage::ArtifactRecord record;
  record.id = storage::NewId(storage::IdKind::kArtifact);
  record.job_id = job_.id;
  record.name = std::string(name);
  record.media_type = std::string(media_type);
  record.sha256 = blob.sha256;
  record.size = blob.size;
  return store_.AddArtifact(std::move(record));
}

Result<storage::ArtifactRecord> JobContext::WriteArtifact(std::string_view name, std::string_view media_type,
                                                          std::string_view bytes) {
  if (auto st = CheckArtifactFields(name, media_type); !st.ok()) return st.error();
  auto blob = blobs_.PutBytes(bytes);
  if (!blob.ok()) return blob.error();
  return Record(name, media_type, *blob);
}

Result<storage::ArtifactRecord> JobContext::WriteArtifactFile(std::string_view name, std::string_view media_type,
                                                              const std::filesystem::path& file) {
  if (auto st = CheckArtifactFields(name, media_type); !st.ok()) return st.error();
  auto blob = blobs_.PutFile(file);
  if (!blob.ok()) return blob.error();
  return Record(name, media_type, *blob);
}

Status HandlerRegistry::Register(std::unique_ptr<JobHandler> handler) {
  if (!handler) return MakeError(ErrorCode::kInvalidArgument, "handler: must not be null");
  const std::string type(handler->type());
  if (!IsTypeName(type)) {
    return MakeError(ErrorCode::kInvalidArgument, "handler type '" + type + "': must be [a-z0-9_], 1..64 bytes");
  }
  if (handlers_.count(type) != 0) {
    return MakeError(ErrorCode::kAlreadyExists, "a handler for job type '" + type + "' is already registered");
  }
  handlers_.emplace(type, std::move(handler));
  return Status::Ok();
}

JobHandler* HandlerRegistry::Find(std::string_view type) const {
  auto it = handlers_.find(type);
  return it == handlers_.end() ? nullptr : it->second.get();
}

std::vector<std::string> HandlerRegistry::Types() const {
  std::vector<std::string> types;
  types.reserve(handlers_.size());
  for (const auto& [type, handler] : handlers_) types.push_back(type);
  return types;
}

}  // namespace asbuilt::jobs
