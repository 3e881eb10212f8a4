#include "server/gateway/static_files.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::gateway {
namespace {

namespace fs = std::filesystem;
using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = temp_.path() / "site";
    fs::create_directories(root_ / "assets");
    fs::create_directories(root_ / "docs");
    WriteFile((root_ / "index.html").string(), "<h1>dash</h1>");
    WriteFile((root_ / "assets" / "app.js").string(), "console.log(1)");
    WriteFile((root_ / "docs" / "index.html").string(), "docs");
    WriteFile((root_ / ".env").string(), "TOKEN=x");
    WriteFile((temp_.path() / "secret.txt").string(), "outside");
    fs::create_symlink(temp_.path() / "secret.txt", root_ / "leak.txt");
    fs::create_directory_symlink(temp_.path(), root_ / "up");
    fs::create_symlink(root_ / "assets" / "app.js", root_ / "alias.js");  // stays inside: fine
  }

  TempDir temp_;
  fs::path root_;
};

TEST_F(StaticFilesTest, ServesFilesAndFolderIndexes) {
  const StaticFiles files(root_);
  EXPECT_EQ(files.Resolve("/"), fs::canonical(root_ / "index.html"));
  EXPECT_EQ(files.Resolve("/index.html"), fs::canonical(root_ / "index.html"));
  EXPECT_EQ(files.Resolve("/assets/app.js"), fs::canonical(root_ / "assets" / "app.js"));
  EXPECT_EQ(files.Resolve("/docs"), fs::canonical(root_ / "docs" / "index.html"));
  EXPECT_EQ(files.Resolve("/docs/"), fs::canonical(root_ / "docs" / "index.html"));
  EXPECT_EQ(files.Resolve("/alias.js"), fs::canonical(root_ / "assets" / "app.js"));
  EXPECT_FALSE(files.Resolve("/missing.html").has_value());
  EXPECT_FALSE(files.Resolve("/assets").has_value());  // a folder without index.html
}

TEST_F(StaticFilesTest, RefusesEverythingThatCouldLeaveTheFolder) {
  const StaticFiles files(root_);
  for (const std::string& bad : std::vector<std::string>{
           "/../secret.txt", "/assets/../../secret.txt", "/..", "/./index.html", "//etc/passwd", "/assets//app.js",
           "/leak.txt", "/up/secret.txt", "/.env", "/assets\\..\\..\\secret.txt",
           std::string("/index.html\0.png", 16), "index.html", "", "/../../../../../../etc/passwd"}) {
    EXPECT_FALSE(files.Resolve(bad).has_value()) << bad;
  }
}

TEST(StaticMediaTypes, ByExtensionCaseInsensitive) {
  EXPECT_EQ(MediaTypeForFile("a/index.HTML"), "text/html; charset=utf-8");
  EXPECT_EQ(MediaTypeForFile("app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(MediaTypeForFile("style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(MediaTypeForFile("logo.svg"), "image/svg+xml");
  EXPECT_EQ(MediaTypeForFile("m.wasm"), "application/wasm");
  EXPECT_EQ(MediaTypeForFile("data.bin"), "application/octet-stream");
  EXPECT_EQ(MediaTypeForFile("noext"), "application/octet-stream");
}

}  // namespace
}  // namespace asbuilt::gateway
