// `asbuilt jobs`, `job ID`, `watch ID`, `cancel ID`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "clients/cli/command_support.h"
#include "clients/cli/commands.h"
#include "clients/cli/enum_names.h"
#include "clients/cli/job_calls.h"
#include "clients/cli/job_request.h"
#include "clients/cli/job_watch.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {
namespace {

struct ListFlags {
  std::string state;
  std::string type;
  int limit = 0;  // 0 = all
};

void Print(const std::string& text) { std::fputs(text.c_str(), stdout); }

std::vector<std::string> JobStateNames() {
  std::vector<std::string> names;
  const auto& descriptor = *v1::JobState_descriptor();
  for (int i = 0; i < descriptor.value_count(); ++i) {
    if (descriptor.value(i)->number() != v1::JOB_STATE_UNSPECIFIED) names.push_back(ShortEnumName(*descriptor.value(i)));
  }
  return names;
}

grpc::Status BuildListRequest(const ListFlags& flags, v1::ListJobsRequest* request) {
  if (!flags.state.empty()) {
    const auto* state = FindEnumValue(*v1::JobState_descriptor(), flags.state);
    if (!state || state->number() == v1::JOB_STATE_UNSPECIFIED) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          fmt::format("unknown job state '{}'; valid states: {}", flags.state,
                                      EnumNameList(*v1::JobState_descriptor(), /*skip_unspecified=*/true)));
    }
    request->set_state(static_cast<v1::JobState>(state->number()));
  }
  if (!flags.type.empty()) {
    v1::JobType type;
    if (grpc::Status status = ParseJobType(flags.type, &type); !status.ok()) return status;
    request->set_type(type);
  }
  return grpc::Status::OK;
}

grpc::Status ListAll(ClientConnection& connection, const ListFlags& flags, v1::ListJobsResponse* all) {
  v1::ListJobsRequest request;
  if (grpc::Status status = BuildListRequest(flags, &request); !status.ok()) return status;
  request.set_page_size(flags.limit > 0 ? std::min(flags.limit, 1000) : 200);
  while (true) {
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::ListJobsResponse page;
    if (grpc::Status status = connection.jobs().ListJobs(&context, request, &page); !status.ok()) return status;
    for (v1::Job& job : *page.mutable_jobs()) {
      if (flags.limit > 0 && all->jobs_size() >= flags.limit) return grpc::Status::OK;
      *all->add_jobs() = std::move(job);
    }
    if (page.next_page_token().empty()) return grpc::Status::OK;
    request.set_page_token(page.next_page_token());
  }
}

int RunList(const GlobalOptions& global, const ListFlags& flags) {
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::ListJobsResponse all;
    if (grpc::Status status = ListAll(connection, flags, &all); !status.ok()) return ReportFailure(status);
    if (global.json) {
      PrintJson(all);
      return 0;
    }
    Print(JobTableHeader() + "\n");
    for (const v1::Job& job : all.jobs()) Print(JobTableRow(job) + "\n");
    return 0;
  });
}

int RunGet(const GlobalOptions& global, const std::string& id) {
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::Job job;
    if (grpc::Status status = GetJob(connection, id, &job); !status.ok()) return ReportFailure(status);
    if (global.json) {
      PrintJson(job);
    } else {
      Print(JobDetails(job));
    }
    return 0;
  });
}

int RunWatch(const GlobalOptions& global, const std::string& id) {
  return WithConnection(global, [&](ClientConnection& connection) {
    WatchOptions options;
    options.progress = global.progress_mode();
    v1::Job job;
    if (grpc::Status status = WatchJobToEnd(connection, id, options, &job); !status.ok()) return ReportFailure(status);
    return ReportJobOutcome(job, global.json);
  });
}

int RunCancel(const GlobalOptions& global, const std::string& id) {
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::Job job;
    if (grpc::Status status = CancelJob(connection, id, &job); !status.ok()) return ReportFailure(status);
    if (global.json) {
      PrintJson(job);
    } else {
      Print(fmt::format("{} {}\n", job.id(), JobStateName(job.state())));
    }
    return 0;
  });
}

// A subcommand taking one job id, running `run` with it.
void AddIdCommand(CLI::App& app, CommandContext& context, const char* name, const char* help,
                  int (*run)(const GlobalOptions&, const std::string&)) {
  auto id = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(name, help);
  command->add_option("id", *id, "job id (job_...)")->required();
  command->callback([id, run, &context] { context.action = [id, run, &context] { return run(context.global, *id); }; });
}

}  // namespace

void AddJobCommands(CLI::App& app, CommandContext& context) {
  auto list = std::make_shared<ListFlags>();
  CLI::App* jobs = app.add_subcommand("jobs", "list jobs (newest first)");
  jobs->add_option("--state", list->state, "only jobs in this state")->check(CLI::IsMember(JobStateNames()));
  jobs->add_option("--type", list->type, "only jobs of this type")->check(CLI::IsMember(JobTypeNames()));
  jobs->add_option("--limit", list->limit, "at most this many (0 = all)")->check(CLI::NonNegativeNumber);
  jobs->callback([list, &context] { context.action = [list, &context] { return RunList(context.global, *list); }; });

  AddIdCommand(app, context, "job", "show one job: state, stage, error, artifacts, messages", &RunGet);
  AddIdCommand(app, context, "watch", "follow a job live (progress, messages) and exit with its outcome", &RunWatch);
  AddIdCommand(app, context, "cancel", "cancel a queued or running job", &RunCancel);
}

}  // namespace asbuilt::cli
