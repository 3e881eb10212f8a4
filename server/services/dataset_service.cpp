#include "server/services/dataset_service.h"

#include <spdlog/spdlog.h>

#include <vector>

#include "server/api/field_checks.h"
#include "server/api/status_mapping.h"
#include "server/services/proto_conversion.h"
#include "server/storage/safe_names.h"

namespace asbuilt::services {
namespace {

constexpr int kDefaultPageSize = 50;

grpc::Status ToStatus(const Error& error) { return api::ToGrpcStatus(error); }

Result<int> PageSize(int32_t requested) {
  if (requested == 0) return kDefaultPageSize;
  if (requested < 0 || requested > storage::kMaxPageSize) {
    return MakeError(ErrorCode::kInvalidArgument, "page_size: must be 0 (= 50) or 1.." +
                                                      std::to_string(storage::kMaxPageSize) + ", got " +
                                                      std::to_string(requested));
  }
  return static_cast<int>(requested);
}

Result<NewUpload> NewUploadFrom(const v1::UploadHeader& header) {
  const auto kind = FromProtoKind(header.kind());
  if (!kind) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "header.kind: required (POINT_CLOUD, IMAGE_SET, DESIGN_MODEL or PIPE_CATALOG), got " +
                         std::to_string(header.kind()));
  }
  NewUpload upload;
  upload.name = header.name();
  upload.kind = *kind;
  upload.total_size = header.total_size();
  upload.sha256 = header.sha256();
  return upload;
}

// A resumed upload must be the one the client created.
Status CheckResumeMatches(const v1::UploadHeader& header, const storage::UploadRecord& record) {
  auto mismatch = [&](const std::string& field, const std::string& given, const std::string& stored) {
    return MakeError(ErrorCode::kFailedPrecondition, "header." + field + ": upload " + record.id + " was created with " +
                                                         stored + ", this header says " + given);
  };
  if (!header.name().empty() && header.name() != record.dataset_name) {
    return mismatch("name", "\"" + header.name() + "\"", "\"" + record.dataset_name + "\"");
  }
  if (header.kind() != v1::DATASET_KIND_UNSPECIFIED && FromProtoKind(header.kind()) != record.kind) {
    return mismatch("kind", v1::DatasetKind_Name(header.kind()), KindLabel(record.kind));
  }
  if (header.total_size() != 0 && header.total_size() != record.expected_size) {
    return mismatch("total_size", std::to_string(header.total_size()), std::to_string(record.expected_size));
  }
  if (!header.sha256().empty() && header.sha256() != record.expected_sha256) {
    return mismatch("sha256", header.sha256(), record.expected_sha256.empty() ? "none" : record.expected_sha256);
  }
  return Status::Ok();
}

}  // namespace

void FillUploadStatus(const UploadState& state, v1::UploadStatus* out) {
  out->set_upload_id(state.record.id);
  out->set_acknowledged_offset(state.acknowledged);
  out->set_total_size(state.record.expected_size);
  out->set_complete(state.complete);
  if (state.dataset) *out->mutable_dataset() = ToProtoDataset(*state.dataset);
  if (!state.complete) SetTimestamp(state.expire_at_us, out->mutable_expire_time());
}

grpc::Status StreamBlob(const storage::BlobStore& blobs, std::string_view sha256, uint64_t offset,
                        grpc::ServerContext* context, grpc::ServerWriter<v1::DataChunk>* writer) {
  auto reader = blobs.Open(sha256);
  if (!reader.ok()) return ToStatus(reader.error());
  if (offset > reader->size()) {
    return ToStatus(MakeError(ErrorCode::kInvalidArgument, "offset: " + std::to_string(offset) +
                                                               " is past the end (" + std::to_string(reader->size()) +
                                                               " bytes)"));
  }
  std::vector<char> buffer(kDownloadChunkBytes);
  v1::DataChunk chunk;
  chunk.set_total_size(reader->size());
  uint64_t at = offset;
  do {
    if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    auto n = reader->ReadAt(at, buffer.data(), buffer.size());
    if (!n.ok()) return ToStatus(n.error());
    chunk.set_offset(at);
    chunk.set_data(buffer.data(), *n);
    if (!writer->Write(chunk)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    at += *n;
    if (*n == 0) break;
  } while (at < reader->size());
  return grpc::Status::OK;
}

Result<UploadState> DatasetServiceImpl::ResumeOrCreate(const Caller& caller, const v1::UploadHeader& header) {
  if (header.upload_id().empty()) {
    auto upload = NewUploadFrom(header);
    if (!upload.ok()) return upload.error();
    return uploads_.Create(caller, *upload);
  }
  auto state = uploads_.Get(caller, header.upload_id());
  if (!state.ok()) return state.error();
  if (auto st = CheckResumeMatches(header, state->record); !st.ok()) return st.error();
  return state;
}

Result<UploadState> DatasetServiceImpl::AppendChunk(const Caller& caller, const std::string& upload_id,
                                                    const v1::DataChunk& chunk) {
  if (chunk.data().size() > kMaxChunkBytes) {
    return MakeError(ErrorCode::kInvalidArgument, "chunk.data: " + std::to_string(chunk.data().size()) +
                                                      " bytes, chunks carry at most 4 MiB");
  }
  auto state = uploads_.Append(caller, upload_id, chunk.offset(), chunk.data());
  if (state.ok()) bytes_received_.fetch_add(chunk.data().size());
  return state;
}

grpc::Status DatasetServiceImpl::UploadDataset(grpc::ServerContext* context,
                                               grpc::ServerReader<v1::UploadDatasetRequest>* reader,
                                               v1::UploadStatus* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  v1::UploadDatasetRequest request;
  if (!reader->Read(&request)) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "empty upload stream");
  if (request.payload_case() != v1::UploadDatasetRequest::kHeader) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "header: the first message of an upload must be its header");
  }
  auto state = ResumeOrCreate(*caller, request.header());
  if (!state.ok()) return ToStatus(state.error());
  const std::string upload_id = state->record.id;
  // Sent at once, so a client cut off before the end knows what to resume.
  context->AddInitialMetadata("asbuilt-upload-id", upload_id);
  reader->SendInitialMetadata();
  while (!state->complete && reader->Read(&request)) {
    if (request.payload_case() != v1::UploadDatasetRequest::kChunk) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "chunk: only the first message is a header");
    }
    state = AppendChunk(*caller, upload_id, request.chunk());
    if (!state.ok()) return ToStatus(state.error());
  }
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
  FillUploadStatus(*state, response);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::CreateUpload(grpc::ServerContext* context, const v1::CreateUploadRequest* request,
                                              v1::UploadStatus* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  if (!request->header().upload_id().empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "header.upload_id: must be empty (resume with GetUploadStatus + UploadChunk)");
  }
  auto upload = NewUploadFrom(request->header());
  if (!upload.ok()) return ToStatus(upload.error());
  auto state = uploads_.Create(*caller, *upload);
  if (!state.ok()) return ToStatus(state.error());
  FillUploadStatus(*state, response);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::UploadChunk(grpc::ServerContext* context, const v1::UploadChunkRequest* request,
                                             v1::UploadStatus* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto state = AppendChunk(*caller, request->upload_id(), request->chunk());
  if (!state.ok()) return ToStatus(state.error());
  FillUploadStatus(*state, response);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::GetUploadStatus(grpc::ServerContext* context,
                                                 const v1::GetUploadStatusRequest* request,
                                                 v1::UploadStatus* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto state = uploads_.Get(*caller, request->upload_id());
  if (!state.ok()) return ToStatus(state.error());
  FillUploadStatus(*state, response);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::CancelUpload(grpc::ServerContext* context, const v1::CancelUploadRequest* request,
                                              v1::CancelUploadResponse*) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  return api::ToGrpcStatus(uploads_.Cancel(*caller, request->upload_id()));
}

Result<storage::DatasetRecord> DatasetServiceImpl::OwnedDataset(const Caller& caller, const std::string& id,
                                                                std::string_view field) {
  if (auto st = storage::ValidateId(id, storage::IdKind::kDataset, field); !st.ok()) return st.error();
  auto dataset = store_.GetDataset(id);
  if (!dataset.ok()) return dataset.error();
  if (dataset->owner != caller.owner) return MakeError(ErrorCode::kNotFound, "dataset " + id + " not found");
  return dataset;
}

grpc::Status DatasetServiceImpl::ListDatasets(grpc::ServerContext* context, const v1::ListDatasetsRequest* request,
                                              v1::ListDatasetsResponse* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto page_size = PageSize(request->page_size());
  if (!page_size.ok()) return ToStatus(page_size.error());
  storage::DatasetFilter filter;
  filter.owner = caller->owner;
  if (request->kind() != v1::DATASET_KIND_UNSPECIFIED) {
    filter.kind = FromProtoKind(request->kind());
    if (!filter.kind) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "kind: unknown dataset kind");
  }
  if (auto st = api::CheckText("name_prefix", request->name_prefix(), storage::kMaxNameBytes, false); !st.ok()) {
    return ToStatus(st.error());
  }
  filter.name_prefix = request->name_prefix();
  storage::PageRequest page;
  page.page_size = *page_size;
  page.page_token = request->page_token();
  auto listed = store_.ListDatasets(filter, page);
  if (!listed.ok()) return ToStatus(listed.error());
  for (const auto& record : listed->items) *response->add_datasets() = ToProtoDataset(record);
  response->set_next_page_token(listed->next_page_token);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::GetDataset(grpc::ServerContext* context, const v1::GetDatasetRequest* request,
                                            v1::Dataset* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto dataset = OwnedDataset(*caller, request->id(), "id");
  if (!dataset.ok()) return ToStatus(dataset.error());
  *response = ToProtoDataset(*dataset);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::DeleteDataset(grpc::ServerContext* context, const v1::DeleteDatasetRequest* request,
                                               v1::DeleteDatasetResponse*) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto dataset = OwnedDataset(*caller, request->id(), "id");
  if (!dataset.ok()) return ToStatus(dataset.error());
  if (auto st = store_.DeleteDataset(dataset->id); !st.ok()) return ToStatus(st.error());
  // Uploads were charged to the token's quota; datasets a job made were not.
  if (caller->has_token() && dataset->source_job_id.empty()) {
    uint64_t size = 0;
    for (const auto& file : dataset->files) size += file.size;
    (void)store_.ReleaseQuota(caller->owner, size);
  }
  spdlog::info("dataset {}: deleted (\"{}\")", dataset->id, dataset->name);
  return grpc::Status::OK;
}

grpc::Status DatasetServiceImpl::DownloadDataset(grpc::ServerContext* context,
                                                 const v1::DownloadDatasetRequest* request,
                                                 grpc::ServerWriter<v1::DataChunk>* writer) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto dataset = OwnedDataset(*caller, request->id(), "id");
  if (!dataset.ok()) return ToStatus(dataset.error());
  if (dataset->files.size() != 1) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, "dataset " + dataset->id + " has " +
                                                                   std::to_string(dataset->files.size()) +
                                                                   " files; download takes one");
  }
  auto slot = streams_.TryAcquire();
  if (!slot) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "too many downloads and watches in progress (" + std::to_string(streams_.capacity()) +
                            "); retry shortly");
  }
  return StreamBlob(blobs_, dataset->files.front().sha256, request->offset(), context, writer);
}

}  // namespace asbuilt::services
