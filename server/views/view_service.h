// asbuilt.v1.ViewService: level-of-detail views of point-cloud datasets for
// viewers (proto/asbuilt/v1/views.proto). Owner checks as the dataset
// service's: another token's dataset is NOT_FOUND.
#pragma once

#include "asbuilt/v1/views.grpc.pb.h"
#include "server/services/caller_auth.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"
#include "server/views/view_cache.h"

namespace asbuilt::views {

class ViewServiceImpl final : public v1::ViewService::Service {
 public:
  ViewServiceImpl(storage::MetadataStore& store, storage::BlobStore& blobs, const services::CallerAuth& auth,
                  ViewCacheOptions options = {})
      : store_(store), auth_(auth), cache_(store, blobs, options) {}

  grpc::Status GetViewIndex(grpc::ServerContext* context, const v1::GetViewIndexRequest* request,
                            v1::ViewIndex* response) override;
  grpc::Status GetViewTiles(grpc::ServerContext* context, const v1::GetViewTilesRequest* request,
                            grpc::ServerWriter<v1::ViewTile>* writer) override;

  // The views this service serves (ViewPrebuilder fills it ahead of requests).
  ViewCache& cache() { return cache_; }

 private:
  Result<std::shared_ptr<const CachedView>> ViewOf(const grpc::ServerContext& context, const std::string& dataset_id,
                                                   bool* built_now);

  storage::MetadataStore& store_;
  const services::CallerAuth& auth_;
  ViewCache cache_;
};

}  // namespace asbuilt::views
