#include "server/storage/blob_store.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sys/stat.h>

#include <algorithm>
#include <string>

#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

std::string Pattern(size_t n, int seed) {
  std::string bytes(n, '\0');
  uint32_t x = static_cast<uint32_t>(seed) * 2654435761u + 1;
  for (auto& c : bytes) {
    x = x * 1664525u + 1013904223u;
    c = static_cast<char>(x >> 24);
  }
  return bytes;
}

class BlobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto dir = DataDirectory::Open(tmp_.path() / "data", {.min_free_bytes = 0});
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(dir.value());
    store_ = std::make_unique<BlobStore>(*dir_);
  }
  std::string ReadAll(const std::string& sha) {
    auto reader = store_->Open(sha);
    EXPECT_TRUE(reader.ok()) << reader.error().ToString();
    std::string out(reader->size(), '\0');
    auto n = reader->ReadAt(0, out.data(), out.size());
    EXPECT_TRUE(n.ok());
    return out;
  }

  testing::TempDir tmp_;
  std::unique_ptr<DataDirectory> dir_;
  std::unique_ptr<BlobStore> store_;
};

TEST_F(BlobStoreTest, PutBytesIsAddressedByItsSha256AndReadsBack) {
  const std::string bytes = Pattern(100000, 1);
  auto info = store_->PutBytes(bytes);
  ASSERT_TRUE(info.ok()) << info.error().ToString();
  EXPECT_EQ(info->sha256, Sha256Hex(bytes));
  EXPECT_EQ(info->size, bytes.size());
  const auto path = dir_->blobs_dir() / info->sha256.substr(0, 2) / info->sha256.substr(2);
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0400u);  // a blob is never modified in place
  EXPECT_TRUE(store_->Exists(info->sha256));
  EXPECT_EQ(ReadAll(info->sha256), bytes);
  EXPECT_TRUE(store_->Verify(info->sha256).ok());
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
}

TEST_F(BlobStoreTest, PathOfAStoredBlobHoldsItsBytes) {
  auto info = store_->PutBytes("path me");
  ASSERT_TRUE(info.ok());
  auto path = store_->Path(info->sha256);
  ASSERT_TRUE(path.ok()) << path.error().ToString();
  std::ifstream in(*path, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "path me");
  EXPECT_EQ(store_->Path(Sha256Hex("absent")).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->Path("../../etc/passwd").error().code, ErrorCode::kInvalidArgument);
}

TEST_F(BlobStoreTest, ReadAtHandlesOffsetsAndTheEnd) {
  const std::string bytes = Pattern(1000, 2);
  auto info = store_->PutBytes(bytes);
  ASSERT_TRUE(info.ok());
  auto reader = store_->Open(info->sha256);
  ASSERT_TRUE(reader.ok());
  char buffer[300];
  auto n = reader->ReadAt(900, buffer, sizeof(buffer));
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 100u);
  EXPECT_EQ(std::string(buffer, 100), bytes.substr(900));
  EXPECT_EQ(*reader->ReadAt(1000, buffer, 10), 0u);
  EXPECT_EQ(*reader->ReadAt(5000, buffer, 10), 0u);
}

TEST_F(BlobStoreTest, StreamedWriterMatchesOneShotAndSameContentIsStoredOnce) {
  const std::string bytes = Pattern(5 * 1024 * 1024 + 3, 3);
  auto writer = store_->NewWriter(bytes.size());
  ASSERT_TRUE(writer.ok());
  for (size_t i = 0; i < bytes.size(); i += 77777) {
    ASSERT_TRUE((*writer)->Write(std::string_view(bytes).substr(i, 77777)).ok());
  }
  EXPECT_EQ((*writer)->bytes_written(), bytes.size());
  auto streamed = (*writer)->Commit();
  ASSERT_TRUE(streamed.ok()) << streamed.error().ToString();
  EXPECT_EQ(streamed->sha256, Sha256Hex(bytes));
  auto again = store_->PutBytes(bytes);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->sha256, streamed->sha256);
  auto listed = store_->List();
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ((*listed)[0].size, bytes.size());
  EXPECT_EQ(ReadAll(streamed->sha256), bytes);
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
}

TEST_F(BlobStoreTest, EmptyBlobIsValid) {
  auto info = store_->PutBytes("");
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->sha256, Sha256Hex(""));
  EXPECT_EQ(info->size, 0u);
  EXPECT_EQ(ReadAll(info->sha256), "");
}

TEST_F(BlobStoreTest, AbandonedWriterLeavesNothing) {
  {
    auto writer = store_->NewWriter();
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->Write(Pattern(3 << 20, 4)).ok());
    EXPECT_FALSE(std::filesystem::is_empty(dir_->tmp_dir()));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
  EXPECT_TRUE(store_->List()->empty());
  EXPECT_FALSE(store_->Exists(Sha256Hex(Pattern(3 << 20, 4))));
}

TEST_F(BlobStoreTest, PutFileCopiesAndAdoptFileMoves) {
  const std::string bytes = Pattern(12345, 5);
  testing::WriteFile(tmp_.File("outside.bin"), bytes);
  auto copied = store_->PutFile(tmp_.File("outside.bin"));
  ASSERT_TRUE(copied.ok());
  EXPECT_EQ(copied->sha256, Sha256Hex(bytes));
  EXPECT_TRUE(std::filesystem::exists(tmp_.File("outside.bin")));

  const std::string other = Pattern(999, 6);
  const auto staged = dir_->uploads_dir() / "x.part";
  testing::WriteFile(staged.string(), other);
  auto digest = Sha256File(staged);
  ASSERT_TRUE(digest.ok());
  auto adopted = store_->AdoptFile(staged, *digest);
  ASSERT_TRUE(adopted.ok()) << adopted.error().ToString();
  EXPECT_FALSE(std::filesystem::exists(staged));
  EXPECT_EQ(ReadAll(adopted->sha256), other);

  // A digest that does not describe the file is refused.
  testing::WriteFile(staged.string(), other + "x");
  EXPECT_FALSE(store_->AdoptFile(staged, *digest).ok());
  EXPECT_EQ(store_->PutFile(tmp_.File("missing")).error().code, ErrorCode::kNotFound);
}

TEST_F(BlobStoreTest, VerifyDetectsCorruption) {
  auto info = store_->PutBytes(Pattern(4096, 7));
  ASSERT_TRUE(info.ok());
  const auto path = dir_->blobs_dir() / info->sha256.substr(0, 2) / info->sha256.substr(2);
  ::chmod(path.c_str(), 0600);
  std::string bytes = testing::ReadFile(path.string());
  bytes[2000] ^= 1;  // one flipped bit
  testing::WriteFile(path.string(), bytes);
  auto st = store_->Verify(info->sha256);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(st.error().message.find(info->sha256), std::string::npos);
  EXPECT_NE(st.error().message.find(Sha256Hex(bytes)), std::string::npos);
}

TEST_F(BlobStoreTest, RemoveAndMissingBlobs) {
  auto info = store_->PutBytes("abc");
  ASSERT_TRUE(info.ok());
  EXPECT_TRUE(store_->Remove(info->sha256).ok());
  EXPECT_FALSE(store_->Exists(info->sha256));
  EXPECT_EQ(store_->Remove(info->sha256).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->Open(info->sha256).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->Verify(info->sha256).error().code, ErrorCode::kNotFound);
}

TEST_F(BlobStoreTest, MalformedHashesNeverReachTheFileSystem) {
  testing::WriteFile((dir_->root() / "secret").string(), "do not serve");
  for (const std::string& bad : {std::string("../secret"), std::string("../../etc/passwd"),
                                std::string(64, 'G'), std::string(63, 'a'), std::string(""),
                                std::string("..") + std::string(62, 'a'), std::string(64, 'A')}) {
    EXPECT_EQ(store_->Open(bad).error().code, ErrorCode::kInvalidArgument) << bad;
    EXPECT_EQ(store_->Verify(bad).error().code, ErrorCode::kInvalidArgument) << bad;
    EXPECT_EQ(store_->Remove(bad).error().code, ErrorCode::kInvalidArgument) << bad;
    EXPECT_FALSE(store_->Exists(bad));
  }
  EXPECT_TRUE(std::filesystem::exists(dir_->root() / "secret"));
}

TEST_F(BlobStoreTest, ListIgnoresForeignFiles) {
  auto a = store_->PutBytes("a");
  auto b = store_->PutBytes("b");
  ASSERT_TRUE(a.ok() && b.ok());
  testing::WriteFile((dir_->blobs_dir() / "README").string(), "x");
  std::filesystem::create_directories(dir_->blobs_dir() / "zz");
  testing::WriteFile((dir_->blobs_dir() / "zz" / "short").string(), "x");
  auto listed = store_->List();
  ASSERT_TRUE(listed.ok());
  std::vector<std::string> shas;
  for (const auto& blob : *listed) shas.push_back(blob.sha256);
  std::sort(shas.begin(), shas.end());
  std::vector<std::string> expected = {a->sha256, b->sha256};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(shas, expected);
}

TEST(BlobStoreSpace, RefusesWhenTheReserveWouldBeCrossed) {
  testing::TempDir tmp;
  auto dir = DataDirectory::Open(tmp.path() / "data", {.min_free_bytes = uint64_t{1} << 62});
  ASSERT_TRUE(dir.ok());
  BlobStore store(**dir);
  auto put = store.PutBytes("hello");
  ASSERT_FALSE(put.ok());
  EXPECT_EQ(put.error().code, ErrorCode::kResourceExhausted);
  EXPECT_TRUE(store.List()->empty());
  EXPECT_TRUE(std::filesystem::is_empty((*dir)->tmp_dir()));
}

}  // namespace
}  // namespace asbuilt::storage
