// `asbuilt serve [asbuiltd flags]`: runs the server binary that was built or
// installed beside this one, with the flags passed through unchanged.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "clients/cli/commands.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {
namespace {

grpc::Status FindServerBinary(std::filesystem::path* server) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return grpc::Status(grpc::StatusCode::NOT_FOUND, fmt::format("cannot find this program's folder: {}", ec.message()));
  *server = self.parent_path() / "asbuiltd";
  if (::access(server->c_str(), X_OK) != 0) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND,
                        fmt::format("{}: no asbuiltd beside asbuilt ({}); build the asbuiltd target or install both",
                                    server->string(), std::strerror(errno)));
  }
  return grpc::Status::OK;
}

int ExecServer(const std::vector<std::string>& flags) {
  std::filesystem::path server;
  if (grpc::Status status = FindServerBinary(&server); !status.ok()) return ReportFailure(status);
  std::vector<std::string> arguments = {server.string()};
  arguments.insert(arguments.end(), flags.begin(), flags.end());
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(server.c_str(), argv.data());
  return ReportFailure(grpc::Status(grpc::StatusCode::UNKNOWN,
                                    fmt::format("{}: cannot run: {}", server.string(), std::strerror(errno))));
}

}  // namespace

void AddServeCommand(CLI::App& app, CommandContext& context) {
  CLI::App* command = app.add_subcommand("serve", "run the server (asbuiltd, from beside this program); every "
                                                  "flag after 'serve' goes to it (asbuilt serve --help lists them)");
  command->prefix_command();
  command->fallthrough(false);
  command->set_help_flag();  // --help belongs to asbuiltd
  command->callback([command, &context] {
    context.action = [flags = command->remaining()] { return ExecServer(flags); };
  });
}

}  // namespace asbuilt::cli
