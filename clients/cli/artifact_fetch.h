// Downloads every artifact of a finished job into a folder, each verified
// against its listed SHA-256 and published atomically (file_download.h).
// Artifact names come from the server, so each must be a plain safe file
// name ([A-Za-z0-9._-], not starting with '.') before it touches the disk.
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>
#include <string>
#include <vector>

#include "asbuilt/v1/artifacts.pb.h"
#include "clients/cli/progress_bar.h"

namespace asbuilt::cli {

class ClientConnection;

struct FetchedArtifact {
  v1::Artifact artifact;
  std::filesystem::path path;
  bool already_present = false;
  uint64_t resumed_from = 0;
};

// FAILED_PRECONDITION unless the job SUCCEEDED; DATA_LOSS (nothing written)
// when an artifact name is not a safe file name or appears twice.
grpc::Status FetchJobArtifacts(ClientConnection& connection, const std::string& job_id,
                               const std::filesystem::path& out_dir, ProgressMode progress,
                               std::vector<FetchedArtifact>* fetched);

// The fetched files as a JSON array text: name, path, mediaType, sizeBytes
// (a string, as protobuf JSON writes 64-bit numbers), sha256, alreadyPresent.
std::string FetchedArtifactsJson(const std::vector<FetchedArtifact>& fetched);

// Downloads a dataset's file to `destination` (same checks and resume).
grpc::Status DownloadDatasetFile(ClientConnection& connection, const std::string& dataset_id,
                                 const std::filesystem::path& destination, ProgressMode progress, v1::Artifact* listed);

}  // namespace asbuilt::cli
