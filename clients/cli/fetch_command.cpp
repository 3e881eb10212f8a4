// `asbuilt fetch JOB --out DIR`: every artifact of a succeeded job.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/cli/artifact_fetch.h"
#include "clients/cli/command_support.h"
#include "clients/cli/commands.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {
namespace {

struct FetchFlags {
  std::string job_id;
  std::string out_dir;
};

int RunFetch(const GlobalOptions& global, const FetchFlags& flags) {
  return WithConnection(global, [&](ClientConnection& connection) {
    std::vector<FetchedArtifact> fetched;
    if (grpc::Status status = FetchJobArtifacts(connection, flags.job_id, flags.out_dir, global.progress_mode(), &fetched);
        !status.ok()) {
      return ReportFailure(status);
    }
    if (global.json) {
      const nlohmann::json document = {{"jobId", flags.job_id},
                                       {"outDir", flags.out_dir},
                                       {"artifacts", nlohmann::json::parse(FetchedArtifactsJson(fetched))}};
      PrintJsonText(document.dump(2));
      return 0;
    }
    for (const FetchedArtifact& file : fetched) {
      std::fputs(fmt::format("{}{}\n", file.path.string(), file.already_present ? "  (already there)" : "").c_str(),
                 stdout);
    }
    return 0;
  });
}

}  // namespace

void AddFetchCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<FetchFlags>();
  CLI::App* command = app.add_subcommand("fetch", "download every artifact of a succeeded job into a folder "
                                                  "(SHA-256 checked, atomic, resumable)");
  command->add_option("job", flags->job_id, "job id (job_...)")->required();
  command->add_option("--out,-o", flags->out_dir, "the folder (created when missing)")->required();
  command->callback([flags, &context] { context.action = [flags, &context] { return RunFetch(context.global, *flags); }; });
}

}  // namespace asbuilt::cli
