// `asbuiltd tokens add NAME [--quota-gb N]` and `asbuiltd tokens list`: API
// tokens are managed on the data directory's database directly (SQLite in
// WAL mode takes a second process safely), so they can be added while the
// server runs. The secret is printed once and only its SHA-256 is stored.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace asbuilt::daemon {

struct TokenCommand {
  enum class Action { kAdd, kList } action = Action::kList;
  std::string name;        // add
  double quota_gb = 0.0;   // add; 0 = unlimited
};

// Prints the new secret (add) or the tokens without secrets (list) on stdout;
// returns an exit code (kExitOk, kExitFailure, kExitUsage).
int RunTokenCommand(const TokenCommand& command, const std::filesystem::path& data_dir);

}  // namespace asbuilt::daemon
