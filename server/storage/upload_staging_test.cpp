#include "server/storage/upload_staging.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "server/storage/safe_names.h"
#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

std::string Pattern(size_t n, int seed) {
  std::string bytes(n, '\0');
  uint32_t x = static_cast<uint32_t>(seed) * 2246822519u + 3;
  for (auto& c : bytes) {
    x = x * 1103515245u + 12345u;
    c = static_cast<char>(x >> 23);
  }
  return bytes;
}

class UploadStagingTest : public ::testing::Test {
 protected:
  void SetUp() override { Reopen(); }
  void Reopen(UploadLimits limits = {}) {
    staging_.reset();
    blobs_.reset();
    dir_.reset();
    auto dir = DataDirectory::Open(tmp_.path() / "data", {.min_free_bytes = 0});
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(dir.value());
    blobs_ = std::make_unique<BlobStore>(*dir_);
    staging_ = std::make_unique<UploadStaging>(*dir_, *blobs_, limits);
  }

  testing::TempDir tmp_;
  std::unique_ptr<DataDirectory> dir_;
  std::unique_ptr<BlobStore> blobs_;
  std::unique_ptr<UploadStaging> staging_;
};

TEST_F(UploadStagingTest, ChunkedUploadBecomesABlob) {
  const std::string data = Pattern(1000003, 1);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size(), Sha256Hex(data)).ok());
  uint64_t offset = 0;
  while (offset < data.size()) {
    auto next = staging_->Append(id, offset, std::string_view(data).substr(offset, 65536));
    ASSERT_TRUE(next.ok()) << next.error().ToString();
    EXPECT_EQ(*next, std::min<uint64_t>(offset + 65536, data.size()));
    offset = *next;
  }
  auto state = staging_->Get(id);
  ASSERT_TRUE(state.ok());
  EXPECT_EQ(state->acknowledged, data.size());
  EXPECT_EQ(state->expected_sha256, Sha256Hex(data));
  auto blob = staging_->Finish(id);
  ASSERT_TRUE(blob.ok()) << blob.error().ToString();
  EXPECT_EQ(blob->sha256, Sha256Hex(data));
  EXPECT_EQ(blob->size, data.size());
  EXPECT_TRUE(blobs_->Verify(blob->sha256).ok());
  EXPECT_EQ(staging_->Get(id).error().code, ErrorCode::kNotFound);
  EXPECT_TRUE(std::filesystem::is_empty(dir_->uploads_dir()));
  EXPECT_TRUE(staging_->List()->empty());
}

TEST_F(UploadStagingTest, GapIsRefusedNamingTheExpectedOffset) {
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, 100).ok());
  ASSERT_EQ(*staging_->Append(id, 0, std::string(10, 'a')), 10u);
  auto gap = staging_->Append(id, 20, std::string(10, 'b'));
  ASSERT_FALSE(gap.ok());
  EXPECT_EQ(gap.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(gap.error().message.find("next expected offset is 10"), std::string::npos) << gap.error().message;
  EXPECT_EQ(staging_->Get(id)->acknowledged, 10u);
}

TEST_F(UploadStagingTest, RetriedChunksAreIdempotentWhenIdentical) {
  const std::string data = Pattern(300, 2);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size()).ok());
  ASSERT_EQ(*staging_->Append(id, 0, data.substr(0, 100)), 100u);
  // The same chunk again (the client missed the acknowledgement).
  EXPECT_EQ(*staging_->Append(id, 0, data.substr(0, 100)), 100u);
  // A chunk that overlaps the end and goes on: only the tail is new.
  EXPECT_EQ(*staging_->Append(id, 50, data.substr(50, 150)), 200u);
  // A differing overlap is refused and changes nothing.
  std::string tampered = data.substr(100, 150);
  tampered[5] ^= 0x40;
  auto differs = staging_->Append(id, 100, tampered);
  ASSERT_FALSE(differs.ok());
  EXPECT_EQ(differs.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(differs.error().message.find("next expected offset is 200"), std::string::npos);
  EXPECT_EQ(*staging_->Append(id, 200, data.substr(200)), 300u);
  EXPECT_EQ(*staging_->Append(id, 300, ""), 300u);  // empty chunk at the end: no-op
  auto blob = staging_->Finish(id);
  ASSERT_TRUE(blob.ok()) << blob.error().ToString();
  EXPECT_EQ(blob->sha256, Sha256Hex(data));
}

TEST_F(UploadStagingTest, SizeLimitsAreResourceExhausted) {
  Reopen(UploadLimits{.max_upload_bytes = 1000});
  const std::string id = NewId(IdKind::kUpload);
  auto too_big = staging_->Begin(id, 1001);
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, ErrorCode::kResourceExhausted);
  ASSERT_TRUE(staging_->Begin(id, 10).ok());
  auto beyond = staging_->Append(id, 0, std::string(11, 'x'));
  ASSERT_FALSE(beyond.ok());
  EXPECT_EQ(beyond.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(beyond.error().message.find("declared size of 10"), std::string::npos);
  EXPECT_EQ(staging_->Get(id)->acknowledged, 0u);
}

TEST_F(UploadStagingTest, FinishChecksSizeAndHash) {
  const std::string data = Pattern(500, 3);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size(), Sha256Hex("something else")).ok());
  ASSERT_TRUE(staging_->Append(id, 0, data.substr(0, 200)).ok());
  auto short_upload = staging_->Finish(id);
  ASSERT_FALSE(short_upload.ok());
  EXPECT_EQ(short_upload.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(short_upload.error().message.find("from offset 200"), std::string::npos);
  ASSERT_TRUE(staging_->Append(id, 200, data.substr(200)).ok());
  auto wrong_hash = staging_->Finish(id);
  ASSERT_FALSE(wrong_hash.ok());
  EXPECT_EQ(wrong_hash.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(wrong_hash.error().message.find(Sha256Hex(data)), std::string::npos);
  EXPECT_FALSE(blobs_->Exists(Sha256Hex(data)));
  EXPECT_TRUE(staging_->Abort(id).ok());
  EXPECT_EQ(staging_->Abort(id).error().code, ErrorCode::kNotFound);
  EXPECT_TRUE(std::filesystem::is_empty(dir_->uploads_dir()));
}

TEST_F(UploadStagingTest, UploadWithoutDeclaredHashAndEmptyUpload) {
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, 3).ok());
  ASSERT_TRUE(staging_->Append(id, 0, "abc").ok());
  auto blob = staging_->Finish(id);
  ASSERT_TRUE(blob.ok());
  EXPECT_EQ(blob->sha256, Sha256Hex("abc"));

  const std::string empty = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(empty, 0).ok());
  auto empty_blob = staging_->Finish(empty);
  ASSERT_TRUE(empty_blob.ok()) << empty_blob.error().ToString();
  EXPECT_EQ(empty_blob->size, 0u);
}

TEST_F(UploadStagingTest, ProgressSurvivesAReopen) {
  const std::string data = Pattern(4096, 4);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size(), Sha256Hex(data)).ok());
  ASSERT_TRUE(staging_->Append(id, 0, data.substr(0, 1000)).ok());
  Reopen();
  auto state = staging_->Get(id);
  ASSERT_TRUE(state.ok());
  EXPECT_EQ(state->acknowledged, 1000u);
  EXPECT_EQ(state->expected_size, data.size());
  ASSERT_EQ(staging_->List()->size(), 1u);
  ASSERT_TRUE(staging_->Append(id, 1000, data.substr(1000)).ok());
  EXPECT_EQ(staging_->Finish(id)->sha256, Sha256Hex(data));
}

TEST_F(UploadStagingTest, FinishInterruptedAfterTheMoveCompletesOnRetry) {
  const std::string data = Pattern(777, 5);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size()).ok());
  ASSERT_TRUE(staging_->Append(id, 0, data).ok());
  // Simulate a crash between the move into the blob store and forgetting the
  // upload: the .meta records the hash, the .part is gone.
  const auto meta = dir_->uploads_dir() / (id + ".meta");
  const auto part = dir_->uploads_dir() / (id + ".part");
  std::string text = testing::ReadFile(meta.string());
  text.replace(text.find("finished_sha256="), std::string("finished_sha256=").size(),
               "finished_sha256=" + Sha256Hex(data));
  testing::WriteFile(meta.string(), text);
  auto digest = Sha256File(part);
  ASSERT_TRUE(digest.ok());
  ASSERT_TRUE(blobs_->AdoptFile(part, *digest).ok());
  auto blob = staging_->Finish(id);
  ASSERT_TRUE(blob.ok()) << blob.error().ToString();
  EXPECT_EQ(blob->sha256, Sha256Hex(data));
  EXPECT_FALSE(std::filesystem::exists(meta));
}

TEST_F(UploadStagingTest, BadIdsAndDuplicatesAndCorruptRecords) {
  for (const std::string bad : {"../../etc/passwd", "up_", "ds_0123456789abcdef0123456789abcdef", "up_x/../y"}) {
    EXPECT_EQ(staging_->Begin(bad, 1).error().code, ErrorCode::kInvalidArgument) << bad;
    EXPECT_EQ(staging_->Append(bad, 0, "x").error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(staging_->Finish(bad).error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(staging_->Abort(bad).error().code, ErrorCode::kInvalidArgument);
  }
  const std::string id = NewId(IdKind::kUpload);
  EXPECT_EQ(staging_->Append(id, 0, "x").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(staging_->Begin(id, 1, "not-a-hash").error().code, ErrorCode::kInvalidArgument);
  ASSERT_TRUE(staging_->Begin(id, 1).ok());
  EXPECT_EQ(staging_->Begin(id, 1).error().code, ErrorCode::kAlreadyExists);
  testing::WriteFile((dir_->uploads_dir() / (id + ".meta")).string(), "garbage\n");
  auto corrupt = staging_->Get(id);
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(corrupt.error().message.find(id + ".meta"), std::string::npos);
}

TEST_F(UploadStagingTest, ConcurrentIdenticalRetriesNeverCorrupt) {
  const std::string data = Pattern(64 * 1024, 6);
  const std::string id = NewId(IdKind::kUpload);
  ASSERT_TRUE(staging_->Begin(id, data.size(), Sha256Hex(data)).ok());
  // Four "connections" send the same chunks; each either gets the offset or a
  // gap error, and the file ends up exactly the data.
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      uint64_t offset = 0;
      while (offset < data.size()) {
        auto next = staging_->Append(id, offset, std::string_view(data).substr(offset, 4096));
        if (next.ok()) offset = *next;
      }
    });
  }
  for (auto& t : threads) t.join();
  auto blob = staging_->Finish(id);
  ASSERT_TRUE(blob.ok()) << blob.error().ToString();
  EXPECT_EQ(blob->sha256, Sha256Hex(data));
}

}  // namespace
}  // namespace asbuilt::storage
