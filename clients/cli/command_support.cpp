#include "clients/cli/command_support.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "clients/cli/exit_codes.h"
#include "clients/cli/job_request.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {

int WithConnection(const GlobalOptions& options, const std::function<int(ClientConnection&)>& body) {
  std::unique_ptr<ClientConnection> connection;
  if (grpc::Status status = ClientConnection::Open(options, &connection); !status.ok()) return ReportFailure(status);
  return body(*connection);
}

int JobOutcomeExitCode(const v1::Job& job) {
  if (job.state() != v1::JOB_STATE_SUCCEEDED) {
    std::string text = fmt::format("asbuilt: job {} {}", job.id(), JobStateName(job.state()));
    if (job.has_error() && !job.error().reason().empty()) text += fmt::format(": {}", FormatJobError(job.error()));
    text += '\n';
    std::fputs(text.c_str(), stderr);
  }
  return ToInt(ExitCodeForJobState(job.state()));
}

int ReportJobOutcome(const v1::Job& job, bool json) {
  if (json) {
    PrintJson(job);
  } else if (job.state() == v1::JOB_STATE_SUCCEEDED) {
    std::fputs(fmt::format("{} succeeded: {} artifact(s)\n", job.id(), job.artifacts_size()).c_str(), stdout);
  }
  return JobOutcomeExitCode(job);
}

void AddJobParamsOptions(CLI::App& command, JobParamsFlags& flags) {
  command.add_option("--params", flags.params_file, "JSON file of the type's parameters (e.g. PreprocessParams), "
                                                    "protobuf JSON mapping")
      ->group("Parameters");
  command.add_option("--set", flags.sets, "FIELD=VALUE of the type's parameters, after --params; nested with '.', "
                                          "lists as name[i] (e.g. --set voxel_size=0.01 --set outliers.k=30); "
                                          "--list-params shows every field")
      ->group("Parameters");
  command.add_option("--seeds", flags.seeds_file, "JSON array of SeedGroup: picks in the dataset's coordinates")
      ->group("Parameters");
  command.add_option("--priority", flags.priority, "higher runs first, -100..100")
      ->check(CLI::Range(-100, 100))
      ->group("Parameters");
  command.add_option("--name", flags.name, "display name of the job")->group("Parameters");
}

}  // namespace asbuilt::cli
