#include "clients/cli/job_watch.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "clients/cli/client_connection.h"
#include "clients/cli/enum_names.h"
#include "clients/cli/exit_codes.h"
#include "clients/cli/job_request.h"
#include "clients/cli/retry_policy.h"

namespace asbuilt::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct WatchState {
  size_t messages_printed = 0;  // over all streams of this watch
  v1::JobEvent last;            // the latest event, for the final job if GetJob fails
  bool finished = false;
};

// One WatchJob stream, until it ends.
grpc::Status FollowStream(ClientConnection& connection, const std::string& job_id, const WatchOptions& options,
                          WatchState& state, ProgressLine& line, Clock::time_point started) {
  grpc::ClientContext context;
  connection.PrepareStream(&context);
  v1::WatchJobRequest request;
  request.set_id(job_id);
  auto reader = connection.jobs().WatchJob(&context, request);
  size_t messages_in_stream = 0;
  v1::JobEvent event;
  while (reader->Read(&event)) {
    for (const v1::JobMessage& message : event.new_messages()) {
      if (messages_in_stream++ < state.messages_printed) continue;  // repeated by the snapshot
      ++state.messages_printed;
      if (!options.print_messages) continue;
      line.Clear();
      std::fputs((FormatJobMessage(message) + "\n").c_str(), stderr);
    }
    if (event.state() != v1::JOB_STATE_UNSPECIFIED) state.last = event;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    line.Show(FormatJobLine(JobStateName(state.last.state()), state.last.stage(), state.last.fraction(), elapsed));
    if (IsFinalState(event.state())) state.finished = true;
  }
  return reader->Finish();
}

grpc::Status FetchFinalJob(ClientConnection& connection, const std::string& job_id, v1::Job* job) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  v1::GetJobRequest request;
  request.set_id(job_id);
  return connection.jobs().GetJob(&context, request, job);
}

}  // namespace

bool IsFinalState(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_CANCELLED;
}

std::string FormatJobMessage(const v1::JobMessage& message) {
  std::string text = fmt::format("[{}] ", ShortEnumName(*v1::MessageLevel_descriptor(), message.level()));
  if (!message.stage().empty()) text += fmt::format("{}: ", message.stage());
  text += message.text();
  return text;
}

grpc::Status WatchJobToEnd(ClientConnection& connection, const std::string& job_id, const WatchOptions& options,
                           v1::Job* job) {
  ProgressLine line(ProgressEnabled(options.progress));
  WatchState state;
  const auto started = Clock::now();
  const int max_retries = options.max_retries < 0 ? kMaxTransientRetries : options.max_retries;
  for (int attempt = 0; !state.finished; ++attempt) {
    grpc::Status status = FollowStream(connection, job_id, options, state, line, started);
    if (state.finished) break;
    // A stream that ended cleanly before a final state (the server shutting
    // down) is treated like a dropped one.
    if (status.ok()) status = grpc::Status(grpc::StatusCode::UNAVAILABLE, "the watch stream ended early");
    if (!IsTransient(status) || attempt >= max_retries) {
      line.Clear();
      return status;
    }
    const auto delay = BackoffDelay(attempt);
    line.Clear();
    spdlog::warn("{} ({}); watching again in {:.1f} s", StatusCodeName(status.error_code()), status.error_message(),
                 std::chrono::duration<double>(delay).count());
    std::this_thread::sleep_for(delay);
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
  line.Finish(FormatJobLine(JobStateName(state.last.state()), state.last.stage(), state.last.fraction(), elapsed));
  if (grpc::Status status = FetchFinalJob(connection, job_id, job); !status.ok()) {
    // The final event carries what a caller needs if the job cannot be re-read.
    spdlog::debug("GetJob after the watch: {}", status.error_message());
    job->Clear();
    job->set_id(job_id);
    job->set_state(state.last.state());
    job->set_stage(state.last.stage());
    job->set_fraction(state.last.fraction());
    *job->mutable_error() = state.last.error();
    *job->mutable_artifacts() = state.last.artifacts();
  }
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
