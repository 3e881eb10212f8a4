#include "clients/cli/run/run_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/cli/command_support.h"
#include "clients/cli/dataset_upload.h"
#include "clients/cli/output_format.h"
#include "clients/cli/run/in_process_run.h"

namespace asbuilt::cli {
namespace {

struct RunFlags {
  std::string type;
  std::vector<std::string> inputs;
  std::string catalog;
  std::string design;
  std::string out_dir;
  std::string data_dir;
  bool keep_data = false;
  int threads = 0;
  JobParamsFlags params;
};

void Print(const std::string& text) { std::fputs(text.c_str(), stdout); }

void PrintSummary(const InProcessRunResult& result, const InProcessRunOptions& options, double seconds) {
  Print(fmt::format("{} {} in {:.1f} s (job {})\n", JobTypeName(options.type), JobStateName(result.job.state()),
                    seconds, result.job.id()));
  for (size_t i = 0; i < result.inputs.size(); ++i) {
    const v1::Dataset& dataset = result.inputs[i];
    Print(fmt::format("  input   {}  {} ({}, {})\n", options.inputs[i].file.string(), dataset.id(),
                      DatasetKindName(dataset.kind()), FormatBytes(dataset.size_bytes())));
  }
  for (const FetchedArtifact& file : result.artifacts) {
    Print(fmt::format("  wrote   {}  ({}, sha256 {})\n", file.path.string(), FormatBytes(file.artifact.size_bytes()),
                      file.artifact.sha256()));
  }
  if (result.data_kept) Print(fmt::format("  data    {}\n", result.data_dir.string()));
}

std::string ResultJson(const InProcessRunResult& result, const InProcessRunOptions& options) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const v1::Dataset& dataset : result.inputs) inputs.push_back(nlohmann::json::parse(MessageToJson(dataset)));
  nlohmann::json document = {{"job", nlohmann::json::parse(MessageToJson(result.job))},
                             {"inputs", inputs},
                             {"outDir", options.out_dir.string()},
                             {"artifacts", nlohmann::json::parse(FetchedArtifactsJson(result.artifacts))}};
  if (result.data_kept) document["dataDir"] = result.data_dir.string();
  return document.dump(2);
}

grpc::Status BuildOptions(const GlobalOptions& global, const RunFlags& flags, InProcessRunOptions* options) {
  if (grpc::Status status = ParseJobType(flags.type, &options->type); !status.ok()) return status;
  for (const std::string& text : flags.inputs) {
    RunInput input;
    if (grpc::Status status = ParseRunInput(text, &input); !status.ok()) return status;
    options->inputs.push_back(input);
  }
  if (!flags.catalog.empty()) options->inputs.push_back({flags.catalog, v1::DATASET_KIND_PIPE_CATALOG});
  if (!flags.design.empty()) options->inputs.push_back({flags.design, v1::DATASET_KIND_DESIGN_MODEL});
  options->params = flags.params;
  options->out_dir = flags.out_dir;
  options->data_dir = flags.data_dir;
  options->keep_data = flags.keep_data;
  options->threads = flags.threads;
  options->progress = global.progress_mode();
  return grpc::Status::OK;
}

int RunInProcess(const GlobalOptions& global, const RunFlags& flags) {
  InProcessRunOptions options;
  if (grpc::Status status = BuildOptions(global, flags, &options); !status.ok()) return ReportFailure(status);
  // The server's own start-up and job logs are noise here unless asked for.
  if (global.verbosity == 0) spdlog::set_level(spdlog::level::warn);
  const auto started = std::chrono::steady_clock::now();
  InProcessRunResult result;
  if (grpc::Status status = RunJobInProcess(options, &result); !status.ok()) return ReportFailure(status);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (global.json) {
    PrintJsonText(ResultJson(result, options));
  } else {
    PrintSummary(result, options, seconds);
  }
  return JobOutcomeExitCode(result.job);
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* command = app.add_subcommand("run", "run one job on local files with no server to start (an in-process "
                                                "server on a private store); writes the artifacts to --out");
  command->add_option("type", flags->type, "job type")->required()->check(CLI::IsMember(JobTypeNames()));
  command->add_option("--in", flags->inputs, "input file, its kind guessed from the name, or KIND:FILE")->required();
  command->add_option("--catalog", flags->catalog, "a pipe catalog (CSV/JSON) for fit_pipes");
  command->add_option("--design", flags->design,
                      "a design model: nominal dimensions (JSON) for measure, the IFC model for bim_update");
  command->add_option("--out,-o", flags->out_dir, "folder for the artifacts (created when missing)")->required();
  AddJobParamsOptions(*command, flags->params);
  command->add_option("--data-dir", flags->data_dir, "keep the store in this folder (default: a temporary one)");
  command->add_flag("--keep-data", flags->keep_data, "keep the temporary store and print where it is");
  command->add_option("--threads", flags->threads, "threads for the job; 0 = every core")->check(CLI::Range(0, 1024));
  command->callback([flags, &context] { context.action = [flags, &context] { return RunInProcess(context.global, *flags); }; });
}

}  // namespace asbuilt::cli
