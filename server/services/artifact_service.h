// asbuilt.v1.ArtifactService: the files a job produced, listed once they are
// complete on disk, and downloaded in chunks (resumable by offset). A
// download sends the artifact's media type in the initial metadata
// "asbuilt-media-type" so the HTTP gateway can set Content-Type.
#pragma once

#include "asbuilt/v1/artifacts.grpc.pb.h"
#include "server/services/caller_auth.h"
#include "server/services/stream_slots.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::services {

class ArtifactServiceImpl final : public v1::ArtifactService::Service {
 public:
  ArtifactServiceImpl(storage::MetadataStore& store, storage::BlobStore& blobs, const CallerAuth& auth,
                      StreamSlots& streams)
      : store_(store), blobs_(blobs), auth_(auth), streams_(streams) {}

  grpc::Status ListArtifacts(grpc::ServerContext* context, const v1::ListArtifactsRequest* request,
                             v1::ListArtifactsResponse* response) override;
  grpc::Status DownloadArtifact(grpc::ServerContext* context, const v1::DownloadArtifactRequest* request,
                                grpc::ServerWriter<v1::DataChunk>* writer) override;

 private:
  Result<std::vector<storage::ArtifactRecord>> OwnedArtifacts(const grpc::ServerContext& context,
                                                              const std::string& job_id);

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  const CallerAuth& auth_;
  StreamSlots& streams_;
};

}  // namespace asbuilt::services
