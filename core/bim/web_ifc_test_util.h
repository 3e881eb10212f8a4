// web-ifc (npm) as the independent IFC reader of the bim tests (test-only,
// header-only): installs tests/ifc_js's pinned web-ifc into the build folder
// once and runs one of its node scripts on a file, parsing the JSON it
// prints. Needs ASBUILT_IFC_JS_DIR / ASBUILT_IFC_JS_CACHE (core/bim/CMakeLists).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.h"

namespace asbuilt::bim::testing {

inline bool OnPath(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

// Empty string on success, else why web-ifc is not available (flock
// serialises parallel ctest processes installing it).
inline std::string EnsureWebIfc() {
  namespace fs = std::filesystem;
  if (!OnPath("node") || !OnPath("npm")) return "node/npm not installed";
  const fs::path cache = ASBUILT_IFC_JS_CACHE;
  if (fs::exists(cache / "node_modules/web-ifc/package.json")) return {};
  fs::create_directories(cache);
  for (const char* f : {"package.json", "package-lock.json"})
    fs::copy_file(fs::path(ASBUILT_IFC_JS_DIR) / f, cache / f, fs::copy_options::overwrite_existing);
  const std::string command = "cd '" + cache.string() +
                              "' && flock .install.lock sh -c '[ -f node_modules/web-ifc/package.json ] || "
                              "npm ci --no-audit --no-fund --loglevel=error' > npm.log 2>&1";
  if (std::system(command.c_str()) != 0)
    return "npm ci failed (offline?); see " + (cache / "npm.log").string();
  return {};
}

// Runs tests/ifc_js/<script> on `ifc`; fails the test when web-ifc cannot read it.
inline nlohmann::json RunWebIfcScript(const std::string& script, const std::string& ifc,
                                      const asbuilt::testing::TempDir& dir) {
  namespace fs = std::filesystem;
  const std::string out = dir.File(script + ".json");
  const std::string err = dir.File(script + ".err");
  const std::string command = "NODE_PATH='" + (fs::path(ASBUILT_IFC_JS_CACHE) / "node_modules").string() +
                              "' node '" + ASBUILT_IFC_JS_DIR + "/" + script + "' '" + ifc + "' > '" + out +
                              "' 2> '" + err + "'";
  const int rc = std::system(command.c_str());
  EXPECT_EQ(rc, 0) << asbuilt::testing::ReadFile(err);
  if (rc != 0) return {};
  return nlohmann::json::parse(asbuilt::testing::ReadFile(out));
}

}  // namespace asbuilt::bim::testing

#define REQUIRE_WEB_IFC()                                                        \
  if (const std::string why = ::asbuilt::bim::testing::EnsureWebIfc(); !why.empty()) \
  GTEST_SKIP() << "web-ifc unavailable: " << why
