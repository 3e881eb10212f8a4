// The life of an upload, behind both upload APIs (the gRPC client stream and
// CreateUpload + UploadChunk for browsers and REST): create (checks, quota),
// append chunks (durable before acknowledged), and on the last byte verify
// the SHA-256, read the file's metadata and register the dataset. Also the
// expiry of abandoned uploads and the repair of what a crash left behind.
//
// Record and staging file go together: the store's upload row says who owns
// it and what it will become; the staging files hold the bytes. Every
// operation on one upload is serialized by a per-upload lock, so two
// clients resending the same chunk cannot interleave.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "server/services/caller_auth.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"
#include "server/storage/upload_staging.h"

namespace asbuilt::v1 {
class DatasetMetadata;
}

namespace asbuilt::services {

// Reads a complete file's metadata (inspect::InspectDataset) and names its
// media type (inspect::MediaTypeForFormat); injected so services do not
// depend on every file format.
struct DatasetInspector {
  std::function<Result<v1::DatasetMetadata>(storage::DatasetKind, const std::filesystem::path&)> inspect;
  std::function<std::string(std::string_view format)> media_type;
};

struct UploadPolicy {
  uint64_t max_upload_bytes = uint64_t{256} << 30;
  int max_open_uploads_per_owner = 64;
  std::chrono::hours expiry{24 * 7};
};

struct NewUpload {
  std::string name;  // the dataset's display name
  storage::DatasetKind kind = storage::DatasetKind::kPointCloud;
  uint64_t total_size = 0;
  std::string sha256;  // "" = not declared
};

struct UploadState {
  storage::UploadRecord record;
  uint64_t acknowledged = 0;
  bool complete = false;
  std::optional<storage::DatasetRecord> dataset;  // when complete
  int64_t expire_at_us = 0;
};

class UploadManager {
 public:
  UploadManager(storage::MetadataStore& store, storage::BlobStore& blobs, storage::UploadStaging& staging,
                DatasetInspector inspector, UploadPolicy policy);

  // kInvalidArgument naming the field (header.name, header.kind, ...),
  // kResourceExhausted over the size limit, the disk, the quota or the number
  // of open uploads.
  Result<UploadState> Create(const Caller& caller, const NewUpload& upload);
  // The upload as `caller` may see it (kNotFound for another owner's).
  Result<UploadState> Get(const Caller& caller, std::string_view upload_id);
  // Stores a chunk (see UploadDatasetRequest in datasets.proto for the rules)
  // and completes the upload when its last byte arrives.
  Result<UploadState> Append(const Caller& caller, std::string_view upload_id, uint64_t offset,
                             std::string_view bytes);
  Status Cancel(const Caller& caller, std::string_view upload_id);

  // Discards uploads idle since before `now - expiry`; returns how many.
  Result<int> ExpireIdle(int64_t now_us);
  // At start-up: staging files without a record (a crash during Create) are
  // removed, and uploads whose bytes all arrived are completed.
  Status Repair();

  const UploadPolicy& policy() const { return policy_; }

 private:
  std::shared_ptr<std::mutex> LockFor(std::string_view upload_id);
  void ForgetLock(std::string_view upload_id);
  Result<storage::UploadRecord> OwnedUpload(const Caller& caller, std::string_view upload_id);
  Result<UploadState> Complete(const storage::UploadRecord& record);
  Status Discard(const storage::UploadRecord& record);
  Status CheckOpenUploads(const Caller& caller);
  UploadState StateOf(const storage::UploadRecord& record, uint64_t acknowledged) const;

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  storage::UploadStaging& staging_;
  DatasetInspector inspector_;
  UploadPolicy policy_;
  std::mutex locks_mutex_;
  std::map<std::string, std::shared_ptr<std::mutex>, std::less<>> locks_;
  std::mutex create_mutex_;  // open-upload count and quota charge are one step
};

}  // namespace asbuilt::services
