// `asbuilt submit TYPE --in ID_OR_JOB:ARTIFACT ... [params] [--watch]`:
// prints the job id (or the Job as JSON); with --watch follows it and exits
// with its outcome.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "clients/cli/command_support.h"
#include "clients/cli/commands.h"
#include "clients/cli/job_calls.h"
#include "clients/cli/job_input_spec.h"
#include "clients/cli/job_request.h"
#include "clients/cli/job_watch.h"
#include "clients/cli/output_format.h"
#include "clients/cli/params_from_flags.h"

namespace asbuilt::cli {
namespace {

struct SubmitFlags {
  std::string type;
  std::vector<std::string> inputs;
  JobParamsFlags params;
  bool watch = false;
  bool list_params = false;
};

int ListParams(v1::JobType type) {
  std::fputs(DescribeFieldPaths(*TypedParamsDescriptor(type)).c_str(), stdout);
  return 0;
}

grpc::Status BuildRequest(const SubmitFlags& flags, v1::JobType type, v1::SubmitJobRequest* request) {
  for (const std::string& text : flags.inputs) {
    if (grpc::Status status = ParseJobInput(text, request->add_inputs()); !status.ok()) return status;
  }
  return ApplyJobParamsFlags(type, flags.params, request);
}

int RunSubmit(const GlobalOptions& global, const SubmitFlags& flags) {
  v1::JobType type = v1::JOB_TYPE_UNSPECIFIED;
  if (grpc::Status status = ParseJobType(flags.type, &type); !status.ok()) return ReportFailure(status);
  if (flags.list_params) return ListParams(type);
  if (flags.inputs.empty()) {
    return ReportFailure(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "--in: give the job's input (ds_... or JOB:ARTIFACT)"));
  }
  v1::SubmitJobRequest request;
  if (grpc::Status status = BuildRequest(flags, type, &request); !status.ok()) return ReportFailure(status);
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::Job job;
    if (grpc::Status status = SubmitJob(connection, request, &job); !status.ok()) return ReportFailure(status);
    if (!flags.watch) {
      if (global.json) {
        PrintJson(job);
      } else {
        std::fputs(fmt::format("{}\n", job.id()).c_str(), stdout);
      }
      return 0;
    }
    if (!global.json) std::fputs(fmt::format("{}\n", job.id()).c_str(), stdout);
    std::fflush(stdout);
    WatchOptions options;
    options.progress = global.progress_mode();
    v1::Job final_job;
    if (grpc::Status status = WatchJobToEnd(connection, job.id(), options, &final_job); !status.ok()) {
      return ReportFailure(status);
    }
    return ReportJobOutcome(final_job, global.json);
  });
}

}  // namespace

void AddSubmitCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<SubmitFlags>();
  CLI::App* command = app.add_subcommand("submit", "submit a job; prints its id");
  command->add_option("type", flags->type, "job type")->required()->check(CLI::IsMember(JobTypeNames()));
  command->add_option("--in", flags->inputs, "input: a dataset id (ds_...) or another job's artifact (job_...:NAME)");
  AddJobParamsOptions(*command, flags->params);
  command->add_flag("--watch,-w", flags->watch, "follow the job to its end and exit with its outcome");
  command->add_flag("--list-params", flags->list_params, "print every parameter field of TYPE (for --set) and exit");
  command->callback([flags, &context] { context.action = [flags, &context] { return RunSubmit(context.global, *flags); }; });
}

}  // namespace asbuilt::cli
