#include "clients/cli/artifact_fetch.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <set>

#include "asbuilt/v1/datasets.pb.h"
#include "clients/cli/client_connection.h"
#include "clients/cli/file_download.h"
#include "clients/cli/job_request.h"
#include "clients/cli/output_format.h"
#include "server/storage/safe_names.h"

namespace asbuilt::cli {
namespace {

grpc::Status CheckNames(const std::string& job_id, const v1::ListArtifactsResponse& listed) {
  std::set<std::string> seen;
  for (const v1::Artifact& artifact : listed.artifacts()) {
    if (Status valid = storage::ValidateArtifactName(artifact.name(), "artifact.name"); !valid.ok()) {
      return grpc::Status(grpc::StatusCode::DATA_LOSS,
                          fmt::format("job {}: refusing artifact name '{}': not a safe file name ({})", job_id,
                                      artifact.name(), valid.error().message));
    }
    if (!seen.insert(artifact.name()).second) {
      return grpc::Status(grpc::StatusCode::DATA_LOSS,
                          fmt::format("job {}: the server listed artifact '{}' twice", job_id, artifact.name()));
    }
  }
  return grpc::Status::OK;
}

grpc::Status RequireSucceeded(ClientConnection& connection, const std::string& job_id) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  v1::GetJobRequest request;
  request.set_id(job_id);
  v1::Job job;
  if (grpc::Status status = connection.jobs().GetJob(&context, request, &job); !status.ok()) return status;
  if (job.state() == v1::JOB_STATE_SUCCEEDED) return grpc::Status::OK;
  const bool finished = job.state() == v1::JOB_STATE_FAILED || job.state() == v1::JOB_STATE_CANCELLED;
  std::string why = fmt::format("job {} {}{}", job_id, finished ? "" : "is ", JobStateName(job.state()));
  if (job.state() == v1::JOB_STATE_FAILED) why += fmt::format(" ({})", FormatJobError(job.error()));
  return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                      fmt::format("{}: only a succeeded job has artifacts (asbuilt watch {} waits for it)", why, job_id));
}

grpc::Status CreateFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) {
    return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                        fmt::format("{}: cannot create the folder: {}", folder.string(), ec.message()));
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status FetchJobArtifacts(ClientConnection& connection, const std::string& job_id,
                               const std::filesystem::path& out_dir, ProgressMode progress,
                               std::vector<FetchedArtifact>* fetched) {
  fetched->clear();
  if (grpc::Status status = RequireSucceeded(connection, job_id); !status.ok()) return status;
  v1::ListArtifactsResponse listed;
  {
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::ListArtifactsRequest request;
    request.set_job_id(job_id);
    if (grpc::Status status = connection.artifacts().ListArtifacts(&context, request, &listed); !status.ok()) {
      return status;
    }
  }
  if (grpc::Status status = CheckNames(job_id, listed); !status.ok()) return status;
  if (grpc::Status status = CreateFolder(out_dir); !status.ok()) return status;

  for (const v1::Artifact& artifact : listed.artifacts()) {
    DownloadSpec spec;
    spec.destination = out_dir / artifact.name();
    spec.size = artifact.size_bytes();
    spec.sha256 = artifact.sha256();
    spec.label = artifact.name();
    spec.progress = progress;
    auto open = [&connection, &job_id, &artifact](grpc::ClientContext* context, uint64_t offset) {
      v1::DownloadArtifactRequest request;
      request.set_job_id(job_id);
      request.set_name(artifact.name());
      request.set_offset(offset);
      return std::unique_ptr<grpc::ClientReaderInterface<v1::DataChunk>>(
          connection.artifacts().DownloadArtifact(context, request));
    };
    DownloadOutcome outcome;
    if (grpc::Status status = DownloadToFile(connection, open, spec, &outcome); !status.ok()) return status;
    spdlog::debug("{}: {}", spec.destination.string(), outcome.already_present ? "already present" : "downloaded");
    fetched->push_back(FetchedArtifact{artifact, spec.destination, outcome.already_present, outcome.resumed_from});
  }
  return grpc::Status::OK;
}

std::string FetchedArtifactsJson(const std::vector<FetchedArtifact>& fetched) {
  nlohmann::json files = nlohmann::json::array();
  for (const FetchedArtifact& file : fetched) {
    files.push_back({{"name", file.artifact.name()},
                     {"path", file.path.string()},
                     {"mediaType", file.artifact.media_type()},
                     {"sizeBytes", std::to_string(file.artifact.size_bytes())},
                     {"sha256", file.artifact.sha256()},
                     {"alreadyPresent", file.already_present}});
  }
  return files.dump();
}

grpc::Status DownloadDatasetFile(ClientConnection& connection, const std::string& dataset_id,
                                 const std::filesystem::path& destination, ProgressMode progress, v1::Artifact* listed) {
  v1::Dataset dataset;
  {
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::GetDatasetRequest request;
    request.set_id(dataset_id);
    if (grpc::Status status = connection.datasets().GetDataset(&context, request, &dataset); !status.ok()) return status;
  }
  if (destination.has_parent_path()) {
    if (grpc::Status status = CreateFolder(destination.parent_path()); !status.ok()) return status;
  }
  DownloadSpec spec;
  spec.destination = destination;
  spec.size = dataset.size_bytes();
  spec.sha256 = dataset.sha256();
  spec.label = "download";
  spec.progress = progress;
  auto open = [&connection, &dataset_id](grpc::ClientContext* context, uint64_t offset) {
    v1::DownloadDatasetRequest request;
    request.set_id(dataset_id);
    request.set_offset(offset);
    return std::unique_ptr<grpc::ClientReaderInterface<v1::DataChunk>>(connection.datasets().DownloadDataset(context, request));
  };
  DownloadOutcome outcome;
  if (grpc::Status status = DownloadToFile(connection, open, spec, &outcome); !status.ok()) return status;
  listed->set_name(dataset.name());
  listed->set_size_bytes(dataset.size_bytes());
  listed->set_sha256(dataset.sha256());
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
