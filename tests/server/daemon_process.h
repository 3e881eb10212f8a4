// A server binary run as a child process by a test: its stdout read line by
// line through a pipe, its stderr kept in a file, signals sent by pid. The
// destructor kills (SIGKILL) and reaps a child that is still running, so a
// failed test never leaves a server behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace asbuilt::testing {

class DaemonProcess {
 public:
  // `env` entries ("NAME=value") are added to (and override) the test's own
  // environment. stderr goes to `stderr_path`.
  DaemonProcess(const std::string& binary, const std::vector<std::string>& args,
                const std::string& stderr_path, const std::vector<std::string>& env = {});
  ~DaemonProcess();
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  const std::string& start_error() const { return start_error_; }

  // The next line of stdout without its '\n'; nullopt at end of file or when
  // none arrives within `timeout` (a hung server fails the test, never the run).
  std::optional<std::string> ReadLine(std::chrono::milliseconds timeout);
  // Everything left on stdout until it closes (after the child exited).
  std::string ReadRest();

  void Signal(int signal_number) const;
  // The exit code, or 128 + the signal that ended it; nullopt when it has not
  // exited within `timeout` (it is then killed with SIGKILL and reaped).
  std::optional<int> Wait(std::chrono::milliseconds timeout);

  std::string Stderr() const;

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string buffer_;  // bytes read past the last returned line
  std::string stderr_path_;
  std::string start_error_;
};

}  // namespace asbuilt::testing
