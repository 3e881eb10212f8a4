#include "core/image/image_archive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/image/image_test_files.h"
#include "tests/support/test_support.h"

namespace asbuilt::image {
namespace {

namespace fs = std::filesystem;
using testing::Bytes;
using testing::Container;
using testing::File;
using testing::Member;
using testing::WriteArchive;
using ::asbuilt::testing::TempDir;

std::vector<Member> ThreePhotos() {
  return {
      {"set/", {}, Member::kDir, {}},
      File("set/IMG_0001.JPG", testing::MakeJpeg(64, 48)),
      File("set/IMG_0002.jpeg", testing::MakeJpeg(64, 48)),
      File("set/notes.txt", std::string("flight notes")),
      File("set/IMG_0003.png", Bytes{0x89, 'P', 'N', 'G'}),
  };
}

class ArchiveContainers : public ::testing::TestWithParam<Container> {};

TEST_P(ArchiveContainers, ListsAndReadsMembersAndNamesTheFormat) {
  TempDir dir;
  const std::string path = dir.File("photos");
  WriteArchive(path, GetParam(), ThreePhotos());
  auto members = ListArchive(path);
  ASSERT_TRUE(members.ok()) << members.error().ToString();
  ASSERT_EQ(members->size(), 5u);
  EXPECT_EQ((*members)[0].type, MemberType::kDirectory);
  EXPECT_EQ((*members)[1].name, "set/IMG_0001.JPG");
  EXPECT_TRUE((*members)[1].regular());
  EXPECT_EQ((*members)[3].size, 12u);

  auto text = ReadArchiveMember(path, "set/notes.txt", 1 << 20);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  EXPECT_EQ(std::string(text->begin(), text->end()), "flight notes");
  auto jpeg = ReadArchiveMember(path, "set/IMG_0002.jpeg", 1 << 20);
  ASSERT_TRUE(jpeg.ok());
  EXPECT_EQ(*jpeg, testing::MakeJpeg(64, 48));

  auto too_big = ReadArchiveMember(path, "set/notes.txt", 5);
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(too_big.error().message.find("set/notes.txt"), std::string::npos);
  auto absent = ReadArchiveMember(path, "set/none.jpg", 1 << 20);
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.error().code, ErrorCode::kNotFound);

  auto reader = ArchiveReader::Open(path);
  ASSERT_TRUE(reader.ok());
  ASSERT_TRUE((*reader)->Next().value());
  const ArchiveFormat expected = GetParam() == Container::kZip     ? ArchiveFormat::kZip
                                 : GetParam() == Container::kTarGz ? ArchiveFormat::kTarGz
                                                                   : ArchiveFormat::kTar;
  EXPECT_EQ((*reader)->format(), expected);
}

TEST_P(ArchiveContainers, ExtractWritesOnlyImagesUnderSafeNames) {
  TempDir dir;
  const std::string path = dir.File("photos");
  std::vector<Member> members = ThreePhotos();
  members.push_back(File("../../escape.jpg", testing::MakeJpeg(8, 8)));
  members.push_back(File("/etc/cron.d/evil.jpg", testing::MakeJpeg(8, 8)));
  members.push_back(File("set/../../../up.jpg", testing::MakeJpeg(8, 8)));
  members.push_back(File("__MACOSX/set/._IMG_0001.JPG", Bytes{0, 5, 22, 7}));
  members.push_back(File("C:\\Users\\me\\photo one.JPG", testing::MakeJpeg(8, 8)));
  members.push_back({"set/link.jpg", {}, Member::kSymlink, "/etc/passwd"});
  const fs::path out = dir.path() / "out";
  WriteArchive(path, GetParam(), members);
  auto report = ExtractImages(path, out);
  ASSERT_TRUE(report.ok()) << report.error().ToString();

  std::vector<std::string> written;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.is_regular_file()) written.push_back(fs::relative(entry.path(), out).string());
    EXPECT_FALSE(entry.is_symlink()) << entry.path();
  }
  std::sort(written.begin(), written.end());
  // The absolute name lands inside out/, the Windows one with '_' for the space.
  const std::vector<std::string> expected = {"Users/me/photo_one.JPG", "etc/cron.d/evil.jpg",
                                             "set/IMG_0001.JPG", "set/IMG_0002.jpeg", "set/IMG_0003.png"};
  EXPECT_EQ(written, expected);
  EXPECT_FALSE(fs::exists(dir.path() / "escape.jpg"));
  EXPECT_FALSE(fs::exists(dir.path().parent_path() / "escape.jpg"));
  EXPECT_FALSE(fs::exists(dir.path() / "up.jpg"));
  ASSERT_EQ(report->images.size(), 5u);
  EXPECT_EQ(report->skipped.size(), 4u);  // two "..", AppleDouble, symlink
  EXPECT_EQ(::asbuilt::testing::ReadFile((out / "set/IMG_0001.JPG").string()),
            [] { const Bytes b = testing::MakeJpeg(64, 48); return std::string(b.begin(), b.end()); }());
}

INSTANTIATE_TEST_SUITE_P(TarTgzZip, ArchiveContainers,
                         ::testing::Values(Container::kTar, Container::kTarGz, Container::kZip));

TEST(ExtractImages, LinksDevicesAndCollisionsAreSkippedNeverFollowed) {
  TempDir dir;
  const std::string path = dir.File("a.tar");
  WriteArchive(path, Container::kTar, {
      File("a b.jpg", testing::MakeJpeg(8, 8)),
      File("a_b.jpg", testing::MakeJpeg(9, 9)),  // same safe name as "a b.jpg"
      {"hard.jpg", {}, Member::kHardlink, "a b.jpg"},
      {"dev.jpg", {}, Member::kCharDevice, {}},
      {"dir", {}, Member::kSymlink, "/tmp"},
      File("dir/x.jpg", testing::MakeJpeg(8, 8)),  // would go through the link if it were made
  });
  const fs::path out = dir.path() / "out";
  auto report = ExtractImages(path, out);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  ASSERT_EQ(report->images.size(), 2u);  // "a b.jpg" and dir/x.jpg (a real directory)
  EXPECT_EQ(report->images[0].path, out / "a_b.jpg");
  EXPECT_TRUE(fs::is_directory(fs::symlink_status(out / "dir")));
  EXPECT_EQ(report->skipped.size(), 3u);  // the collision, the hard link, the device

  // A link planted in the output folder beforehand is not written through.
  TempDir dir2;
  const fs::path out2 = dir2.path() / "out";
  fs::create_directories(out2);
  fs::create_directory_symlink(dir2.path(), out2 / "set");
  const std::string path2 = dir2.File("b.tar");
  WriteArchive(path2, Container::kTar, {File("set/p.jpg", testing::MakeJpeg(8, 8))});
  auto r2 = ExtractImages(path2, out2);
  ASSERT_TRUE(r2.ok()) << r2.error().ToString();
  EXPECT_TRUE(r2->images.empty());
  EXPECT_EQ(r2->skipped.size(), 1u);
  EXPECT_FALSE(fs::exists(dir2.path() / "p.jpg"));
}

TEST(ExtractImages, LimitsAreResourceExhausted) {
  TempDir dir;
  const std::string path = dir.File("a.tgz");
  WriteArchive(path, Container::kTarGz, {File("1.jpg", Bytes(1000, 7)), File("2.jpg", Bytes(1000, 7))});
  auto member = ExtractImages(path, dir.path() / "o1", ExtractOptions{.max_member_bytes = 999});
  ASSERT_FALSE(member.ok());
  EXPECT_EQ(member.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(member.error().message.find("1.jpg"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "o1" / "1.jpg"));  // partial file removed
  auto total = ExtractImages(path, dir.path() / "o2", ExtractOptions{.max_total_bytes = 1500});
  ASSERT_FALSE(total.ok());
  EXPECT_EQ(total.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(total.error().message.find("2.jpg"), std::string::npos);
}

TEST(ArchiveReader, TruncatedArchivesAreInvalidDataNamingArchiveAndMember) {
  TempDir dir;
  for (const Container c : {Container::kTar, Container::kTarGz, Container::kZip}) {
    const std::string path = dir.File("full");
    WriteArchive(path, c, {File("first.jpg", Bytes(20000, 1)), File("second.jpg", Bytes(300000, 2))});
    const std::string bytes = ::asbuilt::testing::ReadFile(path);
    const std::string cut = dir.File("cut");
    ::asbuilt::testing::WriteFile(cut, bytes.substr(0, bytes.size() * 2 / 3));
    Status status = [&]() -> Status {
      auto reader = ArchiveReader::Open(cut);
      if (!reader.ok()) return reader.error();
      while (true) {
        auto more = (*reader)->Next();
        if (!more.ok()) return more.error();
        if (!*more) return Status::Ok();
        auto data = (*reader)->ReadAll(1 << 20);
        if (!data.ok()) return data.error();
      }
    }();
    ASSERT_FALSE(status.ok()) << static_cast<int>(c);
    EXPECT_EQ(status.error().code, ErrorCode::kInvalidData) << status.error().message;
    EXPECT_NE(status.error().message.find(cut), std::string::npos) << status.error().message;
    if (c != Container::kZip) {  // a zip loses its central directory first: no member is reached
      EXPECT_NE(status.error().message.find("second.jpg"), std::string::npos) << status.error().message;
    }
  }
}

TEST(ArchiveReader, NotAnArchiveEmptyAndMissing) {
  TempDir dir;
  const std::string ply = dir.File("cloud");
  ::asbuilt::testing::WriteFile(ply, "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
  auto a = ArchiveReader::Open(ply);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(a.error().message.find(ply), std::string::npos);

  const std::string empty = dir.File("empty");
  ::asbuilt::testing::WriteFile(empty, "");
  auto e = ListArchive(empty);
  ASSERT_TRUE(e.ok()) << e.error().ToString();
  EXPECT_TRUE(e->empty());

  auto m = ArchiveReader::Open(dir.File("missing"));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kNotFound);
}

TEST(SafeMemberPath, RejectsTraversalAndHiddenAndSanitizesTheRest) {
  EXPECT_EQ(SafeMemberPath("a/b.jpg"), fs::path("a/b.jpg"));
  EXPECT_EQ(SafeMemberPath("./a//b.jpg"), fs::path("a/b.jpg"));
  EXPECT_EQ(SafeMemberPath("/abs/x.jpg"), fs::path("abs/x.jpg"));
  EXPECT_EQ(SafeMemberPath("C:\\dir\\x y.JPG"), fs::path("dir/x_y.JPG"));
  EXPECT_EQ(SafeMemberPath("caf\xC3\xA9.jpg"), fs::path("caf__.jpg"));
  EXPECT_EQ(SafeMemberPath("../x.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath("a/../../x.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath("a\\..\\x.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath(".hidden.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath("__MACOSX/x.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath("a/._x.jpg"), std::nullopt);
  EXPECT_EQ(SafeMemberPath(""), std::nullopt);
  EXPECT_EQ(SafeMemberPath("/"), std::nullopt);
  EXPECT_EQ(SafeMemberPath(std::string(256, 'a')), std::nullopt);
  std::string deep;
  for (int i = 0; i < 33; ++i) deep += "d/";
  EXPECT_EQ(SafeMemberPath(deep + "x.jpg"), std::nullopt);
}

TEST(IsImageName, ExtensionsInAnyCase) {
  EXPECT_TRUE(IsImageName("a.JPG"));
  EXPECT_TRUE(IsImageName("a.jpeg"));
  EXPECT_TRUE(IsImageName("dir/a.Png"));
  EXPECT_TRUE(IsImageName("a.TIFF"));
  EXPECT_TRUE(IsImageName("a.tif"));
  EXPECT_FALSE(IsImageName("a.jpg.txt"));
  EXPECT_FALSE(IsImageName("jpg"));
  EXPECT_TRUE(IsJpegName("x.JPEG"));
  EXPECT_FALSE(IsJpegName("x.png"));
}

}  // namespace
}  // namespace asbuilt::image
