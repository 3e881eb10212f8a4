// `asbuilt run`: one job with no server to start. Opens the server's own
// ServiceStack on a private data directory, puts it behind an in-process
// gRPC channel, and drives it with the same client code as upload, submit,
// watch and fetch, so the scripting path and the server path cannot drift.
#pragma once

#include <grpcpp/support/status.h>

#include <filesystem>
#include <string>
#include <vector>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "clients/cli/artifact_fetch.h"
#include "clients/cli/job_request.h"
#include "clients/cli/progress_bar.h"
#include "clients/cli/run_inputs.h"

namespace asbuilt::cli {

struct InProcessRunOptions {
  v1::JobType type = v1::JOB_TYPE_UNSPECIFIED;
  std::vector<RunInput> inputs;
  JobParamsFlags params;
  std::filesystem::path out_dir;
  std::filesystem::path data_dir;  // empty: a fresh temporary folder
  bool keep_data = false;          // keep the temporary folder (always kept when data_dir is given)
  int threads = 0;                 // threads for the job; 0 = every core
  ProgressMode progress = ProgressMode::kAuto;
};

struct InProcessRunResult {
  v1::Job job;                            // final
  std::vector<v1::Dataset> inputs;        // as uploaded, in --in order
  std::vector<FetchedArtifact> artifacts;  // written to out_dir when the job succeeded
  std::filesystem::path data_dir;          // where the store was (removed unless kept)
  bool data_kept = false;
};

// OK when the job ran to a final state (check result->job.state()); an
// error status when something before or after it failed (bad input file,
// refused parameters, writing the artifacts).
grpc::Status RunJobInProcess(const InProcessRunOptions& options, InProcessRunResult* result);

}  // namespace asbuilt::cli
