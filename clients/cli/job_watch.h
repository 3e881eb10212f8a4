// Follows a job to its end over WatchJob: a live progress line (state,
// stage, fraction), each job message printed on stderr as it arrives, and
// the final Job. A dropped stream (server restart) is re-opened with backoff;
// the snapshot that starts each stream repeats old messages, which are
// skipped, so every message is printed once.
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "asbuilt/v1/jobs.pb.h"
#include "clients/cli/progress_bar.h"

namespace asbuilt::cli {

class ClientConnection;

struct WatchOptions {
  ProgressMode progress = ProgressMode::kAuto;
  bool print_messages = true;  // job messages on stderr
  int max_retries = -1;        // -1 = kMaxTransientRetries
};

// OK once the job reached a final state (whatever it is; the caller turns
// that into an exit status); `job` is then the final Job from GetJob.
grpc::Status WatchJobToEnd(ClientConnection& connection, const std::string& job_id, const WatchOptions& options,
                           v1::Job* job);

bool IsFinalState(v1::JobState state);

// "[warning] normals: 12 points without neighbours".
std::string FormatJobMessage(const v1::JobMessage& message);

}  // namespace asbuilt::cli
