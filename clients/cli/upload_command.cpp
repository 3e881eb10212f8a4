// `asbuilt upload FILE --kind K [--name N]`: prints the new dataset's id.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "clients/cli/command_support.h"
#include "clients/cli/commands.h"
#include "clients/cli/dataset_upload.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {
namespace {

struct UploadFlags {
  std::string file;
  std::string kind;
  std::string name;
  double max_rate_mbps = 0;
  size_t chunk_kib = 1024;
  bool no_resume = false;
};

int RunUpload(const GlobalOptions& global, const UploadFlags& flags) {
  UploadOptions options;
  options.file = flags.file;
  options.name = flags.name;
  options.progress = global.progress_mode();
  options.max_rate_mbps = flags.max_rate_mbps;
  options.chunk_bytes = flags.chunk_kib * 1024;
  if (grpc::Status status = ParseDatasetKind(flags.kind, &options.kind); !status.ok()) return ReportFailure(status);
  const ResumeStore resume(flags.no_resume ? std::filesystem::path() : DefaultResumeDirectory());
  return WithConnection(global, [&](ClientConnection& connection) {
    UploadOutcome outcome;
    if (grpc::Status status = UploadDatasetFile(connection, resume, options, &outcome); !status.ok()) {
      return ReportFailure(status);
    }
    if (global.json) {
      PrintJson(outcome.dataset);
    } else {
      std::fputs(fmt::format("{}\n", outcome.dataset.id()).c_str(), stdout);
    }
    return 0;
  });
}

}  // namespace

void AddUploadCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<UploadFlags>();
  CLI::App* command = app.add_subcommand("upload", "upload a file as a dataset (resumable: run it again after an "
                                                   "interruption); prints the dataset id");
  command->add_option("file", flags->file, "the file")->required();
  command->add_option("--kind", flags->kind, "point_cloud, image_set, design_model or pipe_catalog")
      ->required()
      ->check(CLI::IsMember({"point_cloud", "image_set", "design_model", "pipe_catalog"}));
  command->add_option("--name", flags->name, "display name (default: the file's name)");
  command->add_flag("--no-resume", flags->no_resume, "do not keep or use a resume record");
  // For tests that interrupt an upload part-way; not part of the interface.
  command->add_option("--max-rate-mbps", flags->max_rate_mbps)->check(CLI::Range(0.0, 1e6))->group("");
  command->add_option("--chunk-kib", flags->chunk_kib)->check(CLI::Range(1, 4096))->group("");
  command->callback([flags, &context] { context.action = [flags, &context] { return RunUpload(context.global, *flags); }; });
}

}  // namespace asbuilt::cli
