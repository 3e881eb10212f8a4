// Helpers shared by the tests: a fresh temporary folder per test and the
// optional folder of real files from outside (ASBUILT_REAL_DATA).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace asbuilt::testing {

// A new empty folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// $ASBUILT_REAL_DATA/<relative> when the variable is set and the file exists.
std::optional<std::filesystem::path> RealDataFile(const std::string& relative);

// Writes bytes to a file (for hand-made broken inputs).
void WriteFile(const std::string& path, const std::string& bytes);
std::string ReadFile(const std::string& path);

}  // namespace asbuilt::testing

// Skips the current test when the real-data file is not available.
#define ASBUILT_REQUIRE_REAL_DATA(var, relative)                                   \
  const auto var##_opt = ::asbuilt::testing::RealDataFile(relative);              \
  if (!var##_opt) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks " relative; \
  const std::filesystem::path var = *var##_opt
