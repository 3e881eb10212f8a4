#include <gtest/gtest.h>

#include <algorithm>
#include <unordered_set>

#include "server/storage/sha256.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

class DerivedBlobsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SqliteMetadataStoreOptions options;
    options.blob_exists = [this](std::string_view sha) { return blobs_.count(std::string(sha)) > 0; };
    options.now_us = [this] { return clock_ += 10; };
    auto store = SqliteMetadataStore::Open(tmp_.path() / "metadata.sqlite3", options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(*store);
  }
  DerivedBlobRecord Entry(const std::string& key, const std::string& content, uint64_t size) {
    const std::string sha = Sha256Hex(content);
    blobs_.insert(sha);
    DerivedBlobRecord r;
    r.key = key;
    r.sha256 = sha;
    r.size = size;
    return r;
  }

  testing::TempDir tmp_;
  std::unordered_set<std::string> blobs_;
  int64_t clock_ = 1'700'000'000'000'000;
  std::unique_ptr<SqliteMetadataStore> store_;
};

TEST_F(DerivedBlobsTest, PutGetReplaceAndCountAsReferenced) {
  const std::string key = "prepare:v1:" + Sha256Hex("cloud") + ":k30";
  EXPECT_FALSE(store_->GetDerivedBlob(key)->has_value());
  ASSERT_TRUE(store_->PutDerivedBlob(Entry(key, "normals v1", 100)).ok());
  auto got = store_->GetDerivedBlob(key);
  ASSERT_TRUE(got.ok() && got->has_value());
  EXPECT_EQ((*got)->sha256, Sha256Hex("normals v1"));
  EXPECT_EQ((*got)->size, 100u);
  ASSERT_TRUE(store_->PutDerivedBlob(Entry(key, "normals v2", 120)).ok());
  EXPECT_EQ((*store_->GetDerivedBlob(key))->sha256, Sha256Hex("normals v2"));
  const auto referenced = store_->ListReferencedBlobs();
  ASSERT_TRUE(referenced.ok());
  EXPECT_NE(std::find(referenced->begin(), referenced->end(), Sha256Hex("normals v2")), referenced->end());

  DerivedBlobRecord missing_blob;
  missing_blob.key = "prepare:x";
  missing_blob.sha256 = Sha256Hex("never stored");
  EXPECT_EQ(store_->PutDerivedBlob(missing_blob).error().code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(store_->PutDerivedBlob(Entry("../etc", "x", 1)).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(store_->GetDerivedBlob("").error().code, ErrorCode::kInvalidArgument);
}

TEST_F(DerivedBlobsTest, PruneDropsTheLeastRecentlyUsedFirst) {
  ASSERT_TRUE(store_->PutDerivedBlob(Entry("a", "a", 400)).ok());
  ASSERT_TRUE(store_->PutDerivedBlob(Entry("b", "b", 400)).ok());
  ASSERT_TRUE(store_->PutDerivedBlob(Entry("c", "c", 400)).ok());
  ASSERT_TRUE(store_->GetDerivedBlob("a").ok());  // a is now the most recently used
  auto pruned = store_->PruneDerivedBlobs(1000);
  ASSERT_TRUE(pruned.ok());
  EXPECT_EQ(*pruned, 1);
  EXPECT_TRUE(store_->GetDerivedBlob("a")->has_value());
  EXPECT_TRUE(store_->GetDerivedBlob("c")->has_value());
  EXPECT_FALSE(store_->GetDerivedBlob("b")->has_value());
  EXPECT_EQ(*store_->PruneDerivedBlobs(0), 2);
}

}  // namespace
}  // namespace asbuilt::storage
