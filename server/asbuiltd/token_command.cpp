#include "server/asbuiltd/token_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "server/asbuiltd/daemon.h"
#include "server/storage/data_directory.h"
#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"

namespace asbuilt::daemon {
namespace {

// The database, created with its directory layout when it does not exist
// yet (no server has run on this directory).
Result<std::unique_ptr<storage::SqliteMetadataStore>> OpenStore(const std::filesystem::path& data_dir) {
  std::unique_ptr<storage::DataDirectory> dir;  // held only while creating
  const std::filesystem::path db = data_dir / "db" / "metadata.sqlite3";
  std::error_code ec;
  if (!std::filesystem::exists(db, ec)) {
    auto opened = storage::DataDirectory::Open(data_dir);
    if (!opened.ok()) return opened.error();
    dir = std::move(*opened);
  }
  return storage::SqliteMetadataStore::Open(db);
}

}  // namespace

int RunTokenCommand(const TokenCommand& command, const std::filesystem::path& data_dir) {
  auto store = OpenStore(data_dir);
  if (!store.ok()) {
    spdlog::error("{}: {}", data_dir.string(), store.error().message);
    return kExitFailure;
  }
  if (command.action == TokenCommand::Action::kList) {
    auto tokens = (*store)->ListApiTokens();
    if (!tokens.ok()) {
      spdlog::error("{}", tokens.error().message);
      return kExitFailure;
    }
    for (const auto& t : *tokens) {
      fmt::print("{}\t{}\tquota {}\tused {} bytes\n", t.id, t.name,
                 t.quota_bytes == 0 ? std::string("unlimited") : std::to_string(t.quota_bytes) + " bytes", t.used_bytes);
    }
    return kExitOk;
  }
  if (auto st = storage::ValidateName(command.name, "NAME"); !st.ok()) {
    spdlog::error("{}", st.error().message);
    return kExitUsage;
  }
  if (!std::isfinite(command.quota_gb) || command.quota_gb < 0 || command.quota_gb > 1e6) {
    spdlog::error("--quota-gb: must be 0 (unlimited) .. 1000000");
    return kExitUsage;
  }
  const auto quota = static_cast<uint64_t>(std::llround(command.quota_gb * 1e9));
  const std::string secret = storage::NewApiTokenSecret();
  auto token = (*store)->AddApiToken(command.name, secret, quota);
  if (!token.ok()) {
    spdlog::error("{}", token.error().message);
    return kExitFailure;
  }
  spdlog::info("token {} (\"{}\") added; its secret is shown once, below", token->id, token->name);
  fmt::print("{}\n", secret);
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace asbuilt::daemon
