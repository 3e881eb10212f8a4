#include "server/asbuiltd/data_dir.h"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

namespace asbuilt::daemon {
namespace fs = std::filesystem;

namespace {

// An environment variable that names an absolute path (XDG says relative
// values are to be ignored).
const char* AbsolutePathFromEnv(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && value[0] == '/' ? value : nullptr;
}

Error IoError(const fs::path& dir, const std::string& reason) {
  return MakeError(ErrorCode::kIoError, "data directory " + dir.string() + ": " + reason);
}

}  // namespace

Result<fs::path> DefaultDataDir() {
  if (const char* xdg = AbsolutePathFromEnv("XDG_DATA_HOME")) return fs::path(xdg) / "asbuilt";
  if (const char* home = AbsolutePathFromEnv("HOME")) return fs::path(home) / ".local" / "share" / "asbuilt";
  return MakeError(ErrorCode::kNotFound,
                   "no default data directory: neither XDG_DATA_HOME nor HOME is set; pass --data-dir");
}

Status PrepareDataDir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir, ec)) && !fs::is_directory(dir, ec)) {
    return IoError(dir, "exists but is not a directory");
  }
  const bool created = fs::create_directories(dir, ec);
  if (ec) return IoError(dir, "cannot create it: " + ec.message());
  if (created) {
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace, ec);
    if (ec) return IoError(dir, "cannot make it owner-only: " + ec.message());
  }
  if (::access(dir.c_str(), R_OK | W_OK | X_OK) != 0) {
    return IoError(dir, std::string("not readable and writable by this user: ") + std::strerror(errno));
  }
  return Status::Ok();
}

}  // namespace asbuilt::daemon
