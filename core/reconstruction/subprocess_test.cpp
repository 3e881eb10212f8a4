#include "core/reconstruction/subprocess.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <fstream>
#include <thread>

#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

TEST(SubprocessTest, LinesExitCodeAndTail) {
  asbuilt::testing::TempDir dir;
  SubprocessOptions options;
  options.argv = {"/bin/sh", "-c", "echo first; echo second >&2; printf 'no newline'; exit 3"};
  options.log_file = dir.path() / "run.log";
  std::vector<std::string> lines;
  options.on_line = [&](std::string_view line) { lines.emplace_back(line); };
  auto result = RunSubprocess(options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_EQ(result->exit_code, 3);
  EXPECT_FALSE(result->succeeded());
  EXPECT_EQ(lines, (std::vector<std::string>{"first", "second", "no newline"}));
  EXPECT_EQ(result->tail, "first\nsecond\nno newline");
  EXPECT_EQ(asbuilt::testing::ReadFile(options.log_file.string()), "first\nsecond\nno newline");
}

TEST(SubprocessTest, RunsInTheWorkingDirectoryWithoutAShell) {
  asbuilt::testing::TempDir dir;
  SubprocessOptions options;
  options.argv = {"pwd"};
  options.working_directory = dir.path();
  auto result = RunSubprocess(options);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->succeeded());
  EXPECT_EQ(std::filesystem::canonical(result->tail.substr(0, result->tail.size() - 1)),
            std::filesystem::canonical(dir.path()));
  options.argv = {"echo", "$HOME; rm -rf x"};  // arguments pass untouched
  options.working_directory.clear();
  EXPECT_EQ(RunSubprocess(options)->tail, "$HOME; rm -rf x\n");
}

TEST(SubprocessTest, CancelStopsTheWholeProcessGroup) {
  asbuilt::testing::TempDir dir;
  const std::string pid_file = dir.File("grandchild.pid");
  SubprocessOptions options;
  // A grandchild in the background that ignores nothing: it must die with
  // the group, not linger after the shell is gone.
  options.argv = {"/bin/sh", "-c", "sleep 60 & echo $! > " + pid_file + "; echo started; wait"};
  bool started = false;
  options.on_line = [&](std::string_view line) { started = started || line == "started"; };
  options.keep_running = [&] { return !started; };
  options.kill_grace = std::chrono::milliseconds(500);
  auto result = RunSubprocess(options);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->cancelled);
  EXPECT_FALSE(result->succeeded());
  const pid_t grandchild = std::stoi(asbuilt::testing::ReadFile(pid_file));
  // Reaped by init once killed; give it a moment.
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = ::kill(grandchild, 0) != 0 && errno == ESRCH;
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone);
}

TEST(SubprocessTest, SignalAndMissingProgram) {
  SubprocessOptions options;
  options.argv = {"/bin/sh", "-c", "kill -9 $$"};
  auto killed = RunSubprocess(options);
  ASSERT_TRUE(killed.ok());
  EXPECT_EQ(killed->signal, 9);
  options.argv = {"asbuilt-no-such-program-xyz"};
  EXPECT_EQ(RunSubprocess(options).error().code, ErrorCode::kNotFound);
  options.argv.clear();
  EXPECT_EQ(RunSubprocess(options).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::reconstruction
