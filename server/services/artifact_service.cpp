#include "server/services/artifact_service.h"

#include <algorithm>

#include "server/api/status_mapping.h"
#include "server/services/dataset_service.h"
#include "server/services/proto_conversion.h"
#include "server/storage/safe_names.h"

namespace asbuilt::services {

Result<std::vector<storage::ArtifactRecord>> ArtifactServiceImpl::OwnedArtifacts(const grpc::ServerContext& context,
                                                                                 const std::string& job_id) {
  auto caller = auth_.Authenticate(context);
  if (!caller.ok()) return caller.error();
  if (auto st = storage::ValidateId(job_id, storage::IdKind::kJob, "job_id"); !st.ok()) return st.error();
  auto job = store_.GetJob(job_id);
  if (!job.ok()) return job.error();
  if (job->owner != caller->owner) return MakeError(ErrorCode::kNotFound, "job " + job_id + " not found");
  return store_.ListArtifacts(job_id);
}

grpc::Status ArtifactServiceImpl::ListArtifacts(grpc::ServerContext* context, const v1::ListArtifactsRequest* request,
                                                v1::ListArtifactsResponse* response) {
  auto artifacts = OwnedArtifacts(*context, request->job_id());
  if (!artifacts.ok()) return api::ToGrpcStatus(artifacts.error());
  std::sort(artifacts->begin(), artifacts->end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& a : *artifacts) *response->add_artifacts() = ToProtoArtifact(a);
  return grpc::Status::OK;
}

grpc::Status ArtifactServiceImpl::DownloadArtifact(grpc::ServerContext* context,
                                                   const v1::DownloadArtifactRequest* request,
                                                   grpc::ServerWriter<v1::DataChunk>* writer) {
  if (auto st = storage::ValidateArtifactName(request->name(), "name"); !st.ok()) {
    return api::ToGrpcStatus(st.error());
  }
  auto artifacts = OwnedArtifacts(*context, request->job_id());
  if (!artifacts.ok()) return api::ToGrpcStatus(artifacts.error());
  const auto it = std::find_if(artifacts->begin(), artifacts->end(),
                               [&](const auto& a) { return a.name == request->name(); });
  if (it == artifacts->end()) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND,
                        "job " + request->job_id() + " has no artifact \"" + request->name() + "\"");
  }
  auto slot = streams_.TryAcquire();
  if (!slot) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "too many downloads and watches in progress (" + std::to_string(streams_.capacity()) +
                            "); retry shortly");
  }
  context->AddInitialMetadata("asbuilt-media-type", it->media_type);
  return StreamBlob(blobs_, it->sha256, request->offset(), context, writer);
}

}  // namespace asbuilt::services
