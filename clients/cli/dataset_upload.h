// Uploads one local file as a dataset: SHA-256 first, then 1 MiB chunks over
// the UploadDataset client stream. The upload id the server sends in the
// initial metadata ("asbuilt-upload-id") is kept in a resume record, so a
// run cut off by the network, a server restart or Ctrl-C continues from the
// server's acknowledged offset, within this run (UNAVAILABLE is retried
// with backoff) or on the next run of the same command.
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "clients/cli/progress_bar.h"
#include "clients/cli/resume_file.h"

namespace asbuilt::cli {

class ClientConnection;

struct UploadOptions {
  std::filesystem::path file;
  v1::DatasetKind kind = v1::DATASET_KIND_UNSPECIFIED;
  std::string name;              // display name; empty = the file's name
  ProgressMode progress = ProgressMode::kAuto;
  size_t chunk_bytes = 1 << 20;  // 1 MiB (the server takes at most 4 MiB)
  double max_rate_mbps = 0;      // throttle in MB/s (tests interrupt uploads with it); 0 = none
  int max_retries = -1;          // transient failures retried; -1 = kMaxTransientRetries
};

struct UploadOutcome {
  v1::Dataset dataset;
  uint64_t resumed_from = 0;  // bytes the server already had when this run started sending
  std::string upload_id;
};

grpc::Status UploadDatasetFile(ClientConnection& connection, const ResumeStore& resume, const UploadOptions& options,
                               UploadOutcome* outcome);

// "point_cloud" <-> DATASET_KIND_POINT_CLOUD.
grpc::Status ParseDatasetKind(std::string_view name, v1::DatasetKind* kind);
std::string DatasetKindName(v1::DatasetKind kind);

}  // namespace asbuilt::cli
