#include "server/services/upload_manager.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "asbuilt/v1/datasets.pb.h"
#include "server/storage/safe_names.h"
#include "server/storage/sha256.h"

namespace asbuilt::services {
namespace {

Error NoSuchUpload(std::string_view id) {
  return MakeError(ErrorCode::kNotFound, "upload " + std::string(id) + " not found (finished, cancelled or expired)");
}

Status CheckNewUpload(const NewUpload& upload, const UploadPolicy& policy) {
  if (auto st = storage::ValidateName(upload.name, "header.name"); !st.ok()) return st;
  if (upload.total_size == 0) {
    return MakeError(ErrorCode::kInvalidArgument, "header.total_size: must be > 0 (bytes); empty files are no dataset");
  }
  if (upload.total_size > policy.max_upload_bytes) {
    return MakeError(ErrorCode::kResourceExhausted, "header.total_size: " + std::to_string(upload.total_size) +
                                                        " bytes is over this server's upload limit of " +
                                                        std::to_string(policy.max_upload_bytes) + " bytes");
  }
  if (!upload.sha256.empty() && !storage::IsSha256Hex(upload.sha256)) {
    return MakeError(ErrorCode::kInvalidArgument, "header.sha256: must be 64 lower-case hex digits (or empty)");
  }
  return Status::Ok();
}

}  // namespace

UploadManager::UploadManager(storage::MetadataStore& store, storage::BlobStore& blobs,
                             storage::UploadStaging& staging, DatasetInspector inspector, UploadPolicy policy)
    : store_(store), blobs_(blobs), staging_(staging), inspector_(std::move(inspector)), policy_(policy) {}

std::shared_ptr<std::mutex> UploadManager::LockFor(std::string_view upload_id) {
  std::lock_guard<std::mutex> lock(locks_mutex_);
  auto it = locks_.find(upload_id);
  if (it == locks_.end()) it = locks_.emplace(std::string(upload_id), std::make_shared<std::mutex>()).first;
  return it->second;
}

void UploadManager::ForgetLock(std::string_view upload_id) {
  std::lock_guard<std::mutex> lock(locks_mutex_);
  auto it = locks_.find(upload_id);
  if (it != locks_.end()) locks_.erase(it);
}

UploadState UploadManager::StateOf(const storage::UploadRecord& record, uint64_t acknowledged) const {
  UploadState state;
  state.record = record;
  state.acknowledged = acknowledged;
  state.expire_at_us = record.updated_at_us + std::chrono::duration_cast<std::chrono::microseconds>(policy_.expiry).count();
  return state;
}

Status UploadManager::CheckOpenUploads(const Caller& caller) {
  auto all = store_.ListStaleUploads(std::numeric_limits<int64_t>::max());
  if (!all.ok()) return all.error();
  const auto open = std::count_if(all->begin(), all->end(), [&](const auto& u) { return u.owner == caller.owner; });
  if (open >= policy_.max_open_uploads_per_owner) {
    return MakeError(ErrorCode::kResourceExhausted,
                     "too many unfinished uploads (" + std::to_string(open) + ", the limit is " +
                         std::to_string(policy_.max_open_uploads_per_owner) + "): finish or cancel some first");
  }
  return Status::Ok();
}

Result<UploadState> UploadManager::Create(const Caller& caller, const NewUpload& upload) {
  if (auto st = CheckNewUpload(upload, policy_); !st.ok()) return st.error();
  std::lock_guard<std::mutex> create_lock(create_mutex_);
  if (auto st = CheckOpenUploads(caller); !st.ok()) return st.error();
  // The quota is charged for the whole file up front, so a client cannot
  // run many uploads past it in parallel; it is released if the upload ends
  // without a dataset.
  if (caller.has_token()) {
    if (auto st = store_.ChargeQuota(caller.owner, upload.total_size); !st.ok()) return st.error();
  }
  storage::UploadRecord record;
  record.id = storage::NewId(storage::IdKind::kUpload);
  record.owner = caller.owner;
  record.dataset_name = upload.name;
  record.kind = upload.kind;
  record.file_name = upload.name;
  record.expected_size = upload.total_size;
  record.expected_sha256 = upload.sha256;
  auto undo_quota = [&] {
    if (caller.has_token()) (void)store_.ReleaseQuota(caller.owner, upload.total_size);
  };
  // Staging first: a crash between the two leaves files without a record,
  // which Repair removes; never a record whose bytes cannot be stored.
  if (auto st = staging_.Begin(record.id, upload.total_size, upload.sha256); !st.ok()) {
    undo_quota();
    return st.error();
  }
  auto inserted = store_.InsertUpload(record);
  if (!inserted.ok()) {
    (void)staging_.Abort(record.id);
    undo_quota();
    return inserted.error();
  }
  spdlog::info("upload {}: created for \"{}\" ({}, {} bytes, owner {})", record.id, upload.name,
               storage::DatasetKindName(upload.kind), upload.total_size, caller.owner.empty() ? "local" : caller.owner);
  return StateOf(*inserted, 0);
}

Result<storage::UploadRecord> UploadManager::OwnedUpload(const Caller& caller, std::string_view upload_id) {
  if (auto st = storage::ValidateId(upload_id, storage::IdKind::kUpload, "upload_id"); !st.ok()) return st.error();
  auto record = store_.GetUpload(upload_id);
  if (!record.ok()) return record.error().code == ErrorCode::kNotFound ? NoSuchUpload(upload_id) : record.error();
  if (record->owner != caller.owner) return NoSuchUpload(upload_id);
  return record;
}

Result<UploadState> UploadManager::Get(const Caller& caller, std::string_view upload_id) {
  auto record = OwnedUpload(caller, upload_id);
  if (!record.ok()) return record.error();
  auto lock_holder = LockFor(upload_id);
  std::lock_guard<std::mutex> lock(*lock_holder);
  auto staged = staging_.Get(upload_id);
  if (!staged.ok() && staged.error().code != ErrorCode::kNotFound) return staged.error();
  const uint64_t acknowledged = staged.ok() ? staged->acknowledged : record->acknowledged_bytes;
  // All bytes arrived but the server stopped before the dataset existed: a
  // status query finishes the job.
  if (acknowledged == record->expected_size) return Complete(*record);
  return StateOf(*record, acknowledged);
}

Result<UploadState> UploadManager::Append(const Caller& caller, std::string_view upload_id, uint64_t offset,
                                          std::string_view bytes) {
  auto record = OwnedUpload(caller, upload_id);
  if (!record.ok()) return record.error();
  auto lock_holder = LockFor(upload_id);
  std::lock_guard<std::mutex> lock(*lock_holder);
  auto acknowledged = staging_.Append(upload_id, offset, bytes);
  if (!acknowledged.ok()) return acknowledged.error();
  if (auto st = store_.UpdateUploadAcknowledged(upload_id, *acknowledged); !st.ok()) return st.error();
  record->acknowledged_bytes = *acknowledged;
  if (*acknowledged == record->expected_size) return Complete(*record);
  return StateOf(*record, *acknowledged);
}

Result<UploadState> UploadManager::Complete(const storage::UploadRecord& record) {
  auto blob = staging_.Finish(record.id);
  // A crash after Finish moved the bytes and before the dataset was
  // registered: the declared hash names the blob, which is all we need.
  if (!blob.ok() && blob.error().code == ErrorCode::kNotFound && !record.expected_sha256.empty() &&
      blobs_.Exists(record.expected_sha256)) {
    blob = storage::BlobInfo{record.expected_sha256, record.expected_size};
  }
  if (!blob.ok()) {
    // A hash mismatch or lost bytes: the upload cannot become a dataset.
    if (blob.error().code == ErrorCode::kInvalidData || blob.error().code == ErrorCode::kNotFound) {
      (void)Discard(record);
    }
    return blob.error();
  }
  auto path = blobs_.Path(blob->sha256);
  if (!path.ok()) return path.error();
  auto metadata = inspector_.inspect(record.kind, *path);
  if (!metadata.ok()) {
    spdlog::warn("upload {}: refused: {}", record.id, metadata.error().message);
    (void)Discard(record);
    return MakeError(metadata.error().code, "upload " + record.id + " (\"" + record.dataset_name +
                                                "\"): " + metadata.error().message);
  }
  storage::DatasetRecord dataset;
  dataset.id = storage::NewId(storage::IdKind::kDataset);
  dataset.name = record.dataset_name;
  dataset.kind = record.kind;
  dataset.owner = record.owner;
  dataset.files.push_back(
      storage::DatasetFile{record.file_name, blob->sha256, blob->size, inspector_.media_type(metadata->format())});
  dataset.metadata = metadata->SerializeAsString();
  auto inserted = store_.InsertDataset(dataset);
  if (!inserted.ok()) return inserted.error();
  if (auto st = store_.DeleteUpload(record.id); !st.ok() && st.error().code != ErrorCode::kNotFound) {
    spdlog::warn("upload {}: dataset {} registered, but the upload record stays: {}", record.id, dataset.id,
                 st.error().message);
  }
  ForgetLock(record.id);
  spdlog::info("upload {}: complete, dataset {} ({} bytes, sha256 {}, format {})", record.id, dataset.id, blob->size,
               blob->sha256, metadata->format());
  UploadState state = StateOf(record, record.expected_size);
  state.complete = true;
  state.dataset = std::move(*inserted);
  return state;
}

Status UploadManager::Discard(const storage::UploadRecord& record) {
  auto aborted = staging_.Abort(record.id);
  auto deleted = store_.DeleteUpload(record.id);
  if (!record.owner.empty()) (void)store_.ReleaseQuota(record.owner, record.expected_size);
  ForgetLock(record.id);
  if (!deleted.ok() && deleted.error().code != ErrorCode::kNotFound) return deleted;
  if (!aborted.ok() && aborted.error().code != ErrorCode::kNotFound) return aborted;
  return Status::Ok();
}

Status UploadManager::Cancel(const Caller& caller, std::string_view upload_id) {
  auto record = OwnedUpload(caller, upload_id);
  if (!record.ok()) return record.error();
  auto lock_holder = LockFor(upload_id);
  std::lock_guard<std::mutex> lock(*lock_holder);
  spdlog::info("upload {}: cancelled by its client", upload_id);
  return Discard(*record);
}

Result<int> UploadManager::ExpireIdle(int64_t now_us) {
  const int64_t cutoff = now_us - std::chrono::duration_cast<std::chrono::microseconds>(policy_.expiry).count();
  auto stale = store_.ListStaleUploads(cutoff);
  if (!stale.ok()) return stale.error();
  int expired = 0;
  for (const auto& record : *stale) {
    auto lock_holder = LockFor(record.id);
    std::lock_guard<std::mutex> lock(*lock_holder);
    if (Discard(record).ok()) ++expired;
    spdlog::info("upload {}: expired after {} h without a chunk", record.id, policy_.expiry.count());
  }
  return expired;
}

Status UploadManager::Repair() {
  auto staged = staging_.List();
  if (!staged.ok()) return staged.error();
  for (const auto& id : *staged) {
    auto record = store_.GetUpload(id);
    if (!record.ok() && record.error().code == ErrorCode::kNotFound) {
      spdlog::info("upload {}: staging files without a record (a crash during create): removed", id);
      (void)staging_.Abort(id);
    }
  }
  auto all = store_.ListStaleUploads(std::numeric_limits<int64_t>::max());
  if (!all.ok()) return all.error();
  for (const auto& record : *all) {
    auto st = staging_.Get(record.id);
    const uint64_t have = st.ok() ? st->acknowledged : record.acknowledged_bytes;
    if (have == record.expected_size) {
      auto done = Complete(record);
      if (!done.ok()) spdlog::warn("upload {}: could not complete after restart: {}", record.id, done.error().message);
    } else if (!st.ok() && st.error().code == ErrorCode::kNotFound) {
      spdlog::warn("upload {}: its bytes are gone: removed", record.id);
      (void)Discard(record);
    }
  }
  return Status::Ok();
}

}  // namespace asbuilt::services
