// Runs an external program (COLMAP) as a child in its own process group,
// feeding each line of its stdout and stderr to a callback, and stops the
// whole group (COLMAP's worker threads and any children) when the caller
// cancels: SIGTERM, then SIGKILL after a grace period. No shell is involved:
// arguments are passed as they are.
//
// No existing helper in the repository did this (tests/server's
// daemon_process.cpp spawns the daemon for tests only), so it lives here.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::reconstruction {

struct SubprocessOptions {
  std::vector<std::string> argv;             // argv[0] is looked up on PATH when it has no '/'
  std::filesystem::path working_directory;   // empty = the caller's
  // Every output line (without its newline). Optional.
  std::function<void(std::string_view line)> on_line;
  // Polled at least every poll_interval (also while the child is silent);
  // false stops the child.
  std::function<bool()> keep_running;
  std::chrono::milliseconds poll_interval{100};
  std::chrono::milliseconds kill_grace{2000};  // SIGTERM -> SIGKILL
  std::filesystem::path log_file;              // when set, all output is appended here too
  size_t tail_bytes = 4096;                    // how much of the output the result keeps
};

struct SubprocessResult {
  int exit_code = -1;    // when it exited
  int signal = 0;        // when a signal ended it
  bool cancelled = false;  // keep_running returned false and the group was stopped
  std::string tail;      // the last tail_bytes of output
  bool succeeded() const { return !cancelled && signal == 0 && exit_code == 0; }
};

// kInvalidArgument for an empty argv; kNotFound when the program does not
// exist; kIoError when the pipe or spawn fails. A child that fails is a
// result (exit code, signal), not an error.
Result<SubprocessResult> RunSubprocess(const SubprocessOptions& options);

}  // namespace asbuilt::reconstruction
