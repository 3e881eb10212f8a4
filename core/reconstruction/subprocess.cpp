#include "core/reconstruction/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>

extern char** environ;

namespace asbuilt::reconstruction {
namespace {

Error SystemError(std::string_view what) {
  return MakeError(ErrorCode::kIoError, fmt::format("{}: {}", what, std::strerror(errno)));
}

// Splits the byte stream into lines for the callback; COLMAP ends progress
// lines with '\n' (and sometimes '\r').
class LineSplitter {
 public:
  LineSplitter(const SubprocessOptions& options, std::string& tail) : options_(options), tail_(tail) {
    if (!options.log_file.empty()) log_.open(options.log_file, std::ios::app | std::ios::binary);
  }
  void Add(const char* data, size_t n) {
    if (log_.is_open()) log_.write(data, static_cast<std::streamsize>(n));
    tail_.append(data, n);
    if (tail_.size() > 2 * options_.tail_bytes) tail_.erase(0, tail_.size() - options_.tail_bytes);
    for (size_t i = 0; i < n; ++i) {
      if (data[i] == '\n' || data[i] == '\r') {
        Flush();
      } else {
        pending_.push_back(data[i]);
      }
    }
  }
  void Flush() {
    if (!pending_.empty() && options_.on_line) options_.on_line(pending_);
    pending_.clear();
  }

 private:
  const SubprocessOptions& options_;
  std::string& tail_;
  std::string pending_;
  std::ofstream log_;
};

void StopGroup(pid_t pid, std::chrono::milliseconds grace) {
  ::kill(-pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ::kill(-pid, SIGKILL);  // anything the leader left behind in the group
      return;
    }
    ::usleep(20000);
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, &status, 0);
}

struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnSetup(int write_fd, const std::filesystem::path& cwd) {
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, write_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, write_fd, STDERR_FILENO);
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
    posix_spawnattr_init(&attributes);
    // Its own process group, so cancellation reaches every process it
    // starts; default signal handling and an empty mask, whatever the
    // server's threads had.
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setsigdefault(&attributes, &all);
    posix_spawnattr_setpgroup(&attributes, 0);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
};

// Reads until the child closes its output or keep_running says stop.
bool Pump(int fd, const SubprocessOptions& options, LineSplitter& lines) {
  char buffer[8192];
  for (;;) {
    if (options.keep_running && !options.keep_running()) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(options.poll_interval.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    lines.Add(buffer, static_cast<size_t>(n));
  }
}

}  // namespace

Result<SubprocessResult> RunSubprocess(const SubprocessOptions& options) {
  if (options.argv.empty() || options.argv[0].empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "subprocess: no program given");
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return SystemError("subprocess: pipe");
  std::vector<char*> argv;
  for (const std::string& a : options.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  int spawned = 0;
  {
    SpawnSetup setup(fds[1], options.working_directory);
    spawned = ::posix_spawnp(&pid, argv[0], &setup.actions, &setup.attributes, argv.data(), environ);
  }
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    if (spawned == ENOENT) {
      return MakeError(ErrorCode::kNotFound, fmt::format("{}: program not found", options.argv[0]));
    }
    errno = spawned;
    return SystemError(fmt::format("subprocess: cannot start {}", options.argv[0]));
  }
  SubprocessResult result;
  LineSplitter lines(options, result.tail);
  const bool finished = Pump(fds[0], options, lines);
  lines.Flush();
  ::close(fds[0]);
  if (!finished) {
    StopGroup(pid, options.kill_grace);
    result.cancelled = true;
  } else {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  }
  if (result.tail.size() > options.tail_bytes) result.tail.erase(0, result.tail.size() - options.tail_bytes);
  return result;
}

}  // namespace asbuilt::reconstruction
