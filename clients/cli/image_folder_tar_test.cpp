#include "clients/cli/image_folder_tar.h"

#include <gtest/gtest.h>

#include <string>

#include "core/image/image_archive.h"
#include "tests/support/test_support.h"

namespace asbuilt::cli {
namespace {

TEST(ImageFolderTar, PacksThePhotosInNameOrderAndTheServerReaderReadsThemBack) {
  testing::TempDir dir;
  const auto folder = dir.path() / "flight";
  std::filesystem::create_directories(folder / "sub");
  const std::string a(1000, 'a'), b(512, 'b');
  testing::WriteFile((folder / "IMG_0002.JPG").string(), b);
  testing::WriteFile((folder / "IMG_0001.jpg").string(), a);
  testing::WriteFile((folder / "notes.txt").string(), "not a photo");
  testing::WriteFile((folder / "sub" / "IMG_0003.jpg").string(), "deeper");
  const auto tar = dir.path() / "flight.tar";
  size_t images = 0;
  ASSERT_TRUE(PackImageFolder(folder, tar, &images).ok());
  EXPECT_EQ(images, 2u);
  auto members = image::ListArchive(tar);
  ASSERT_TRUE(members.ok()) << members.error().ToString();
  ASSERT_EQ(members->size(), 2u);
  EXPECT_EQ((*members)[0].name, "IMG_0001.jpg");
  EXPECT_EQ((*members)[1].name, "IMG_0002.JPG");
  EXPECT_EQ((*members)[0].size, 1000u);
  auto bytes = image::ReadArchiveMember(tar, "IMG_0002.JPG", 1 << 20);
  ASSERT_TRUE(bytes.ok()) << bytes.error().ToString();
  EXPECT_EQ(std::string(bytes->begin(), bytes->end()), b);
}

TEST(ImageFolderTar, AFolderWithoutPhotosOrUnwritableOutputIsAClearError) {
  testing::TempDir dir;
  testing::WriteFile((dir.path() / "a.txt").string(), "x");
  auto st = PackImageFolder(dir.path(), dir.path() / "out.tar", nullptr);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("no .jpg/.jpeg photo"), std::string::npos) << st.error_message();
  testing::WriteFile((dir.path() / "p.jpg").string(), "x");
  st = PackImageFolder(dir.path(), dir.path() / "missing" / "out.tar", nullptr);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_NE(st.error_message().find("cannot create"), std::string::npos) << st.error_message();
}

}  // namespace
}  // namespace asbuilt::cli
