// asbuilt.v1.DatasetService: uploads (client stream, or CreateUpload +
// UploadChunk), listing, metadata, deletion and download of datasets. Every
// call authenticates first and only sees the caller's own records.
#pragma once

#include <atomic>

#include "asbuilt/v1/datasets.grpc.pb.h"
#include "server/services/caller_auth.h"
#include "server/services/stream_slots.h"
#include "server/services/upload_manager.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::services {

// The chunk size of downloads (DataChunk allows up to 4 MiB).
inline constexpr size_t kDownloadChunkBytes = size_t{1} << 20;
inline constexpr size_t kMaxChunkBytes = size_t{4} << 20;

class DatasetServiceImpl final : public v1::DatasetService::Service {
 public:
  DatasetServiceImpl(storage::MetadataStore& store, storage::BlobStore& blobs, UploadManager& uploads,
                     const CallerAuth& auth, StreamSlots& streams)
      : store_(store), blobs_(blobs), uploads_(uploads), auth_(auth), streams_(streams) {}

  grpc::Status UploadDataset(grpc::ServerContext* context, grpc::ServerReader<v1::UploadDatasetRequest>* reader,
                             v1::UploadStatus* response) override;
  grpc::Status CreateUpload(grpc::ServerContext* context, const v1::CreateUploadRequest* request,
                            v1::UploadStatus* response) override;
  grpc::Status UploadChunk(grpc::ServerContext* context, const v1::UploadChunkRequest* request,
                           v1::UploadStatus* response) override;
  grpc::Status GetUploadStatus(grpc::ServerContext* context, const v1::GetUploadStatusRequest* request,
                               v1::UploadStatus* response) override;
  grpc::Status CancelUpload(grpc::ServerContext* context, const v1::CancelUploadRequest* request,
                            v1::CancelUploadResponse* response) override;
  grpc::Status ListDatasets(grpc::ServerContext* context, const v1::ListDatasetsRequest* request,
                            v1::ListDatasetsResponse* response) override;
  grpc::Status GetDataset(grpc::ServerContext* context, const v1::GetDatasetRequest* request,
                          v1::Dataset* response) override;
  grpc::Status DeleteDataset(grpc::ServerContext* context, const v1::DeleteDatasetRequest* request,
                             v1::DeleteDatasetResponse* response) override;
  grpc::Status DownloadDataset(grpc::ServerContext* context, const v1::DownloadDatasetRequest* request,
                               grpc::ServerWriter<v1::DataChunk>* writer) override;

  uint64_t bytes_received() const { return bytes_received_.load(); }

 private:
  Result<storage::DatasetRecord> OwnedDataset(const Caller& caller, const std::string& id, std::string_view field);
  Result<UploadState> ResumeOrCreate(const Caller& caller, const v1::UploadHeader& header);
  Result<UploadState> AppendChunk(const Caller& caller, const std::string& upload_id, const v1::DataChunk& chunk);

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  UploadManager& uploads_;
  const CallerAuth& auth_;
  StreamSlots& streams_;
  std::atomic<uint64_t> bytes_received_{0};
};

// The UploadStatus message of an upload's state.
void FillUploadStatus(const UploadState& state, v1::UploadStatus* out);

// Streams a blob from `offset` in kDownloadChunkBytes pieces; stops early
// when the client goes away. kInvalidArgument for an offset past the end.
grpc::Status StreamBlob(const storage::BlobStore& blobs, std::string_view sha256, uint64_t offset,
                        grpc::ServerContext* context, grpc::ServerWriter<v1::DataChunk>* writer);

}  // namespace asbuilt::services
