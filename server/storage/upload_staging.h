// Resumable uploads, staged as files until they are complete:
//
//   uploads/<id>.meta  what the client declared (size, optional SHA-256), written once
//   uploads/<id>.part  the bytes received so far
//
// The acknowledged offset is the length of the .part file. Append writes a
// chunk and fdatasyncs it before returning the new offset, so an offset the
// client has been told survives kill -9 and power loss. (ext4, XFS and btrfs
// only grow a file's on-disk length once its data is written, so a crash can
// shorten an unacknowledged tail but never lengthen the file over garbage;
// the SHA-256 check in Finish is the final guard either way.)
//
// Finish checks the size and hash and moves the file into the blob store
// without copying. Ids must be server-made up_ ids: they name the files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "server/storage/blob_store.h"
#include "server/storage/data_directory.h"

namespace asbuilt::storage {

struct UploadLimits {
  uint64_t max_upload_bytes = uint64_t{256} << 30;  // one file; larger is kResourceExhausted
};

struct StagedUpload {
  std::string upload_id;
  uint64_t expected_size = 0;
  std::string expected_sha256;  // empty when the client did not declare one
  uint64_t acknowledged = 0;    // bytes durably received: the next chunk's offset
};

class UploadStaging {
 public:
  UploadStaging(const DataDirectory& dir, BlobStore& blobs, UploadLimits limits = {})
      : dir_(dir), blobs_(blobs), limits_(limits) {}

  // kAlreadyExists for an id in use; kResourceExhausted above the size limit or
  // when the disk lacks room for expected_size.
  Status Begin(std::string_view upload_id, uint64_t expected_size, std::string_view expected_sha256 = "");
  // Accepts a chunk at offset == acknowledged and returns the new acknowledged
  // offset. A retried chunk that overlaps what is already there is accepted
  // when the overlap is byte-identical (only its new tail is written). A gap
  // or a differing overlap is kFailedPrecondition naming the expected offset;
  // bytes beyond the declared size are kResourceExhausted.
  Result<uint64_t> Append(std::string_view upload_id, uint64_t offset, std::string_view bytes);
  Result<StagedUpload> Get(std::string_view upload_id) const;
  // Verifies size and SHA-256, moves the data into the blob store and forgets
  // the upload. Safe to retry after a crash part-way.
  Result<BlobInfo> Finish(std::string_view upload_id);
  Status Abort(std::string_view upload_id);
  // Ids of all uploads in progress (for expiry by the server).
  Result<std::vector<std::string>> List() const;

 private:
  std::filesystem::path MetaPath(std::string_view id) const;
  std::filesystem::path PartPath(std::string_view id) const;

  const DataDirectory& dir_;
  BlobStore& blobs_;
  UploadLimits limits_;
};

}  // namespace asbuilt::storage
