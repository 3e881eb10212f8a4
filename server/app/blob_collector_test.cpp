#include "server/app/blob_collector.h"

#include <gtest/gtest.h>
#include <utime.h>

#include "server/storage/data_directory.h"
#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::app {
namespace {

void Age(const storage::BlobStore& blobs, const std::string& sha, std::chrono::hours by) {
  auto path = blobs.Path(sha);
  ASSERT_TRUE(path.ok());
  struct utimbuf times {};
  times.actime = times.modtime = std::time(nullptr) - std::chrono::duration_cast<std::chrono::seconds>(by).count();
  ASSERT_EQ(::utime(path->c_str(), &times), 0);
}

TEST(BlobCollector, RemovesOnlyOldBlobsThatNoRecordRefersTo) {
  ::asbuilt::testing::TempDir tmp;
  auto dir = storage::DataDirectory::Open(tmp.path() / "data");
  ASSERT_TRUE(dir.ok());
  storage::BlobStore blobs(**dir);
  storage::SqliteMetadataStoreOptions options;
  options.blob_exists = [&blobs](std::string_view sha) { return blobs.Exists(sha); };
  auto store = storage::SqliteMetadataStore::Open((*dir)->database_path(), options);
  ASSERT_TRUE(store.ok());

  auto kept = blobs.PutBytes("a dataset's bytes");
  auto orphan = blobs.PutBytes("a deleted dataset's bytes");
  auto young = blobs.PutBytes("an upload about to be registered");
  ASSERT_TRUE(kept.ok() && orphan.ok() && young.ok());
  storage::DatasetRecord dataset;
  dataset.id = storage::NewId(storage::IdKind::kDataset);
  dataset.name = "scan";
  dataset.files.push_back(storage::DatasetFile{"scan.ply", kept->sha256, kept->size, "application/x-ply"});
  ASSERT_TRUE((*store)->InsertDataset(dataset).ok());
  Age(blobs, kept->sha256, std::chrono::hours(48));
  Age(blobs, orphan->sha256, std::chrono::hours(48));

  auto collected = CollectUnreferencedBlobs(**store, blobs);
  ASSERT_TRUE(collected.ok()) << collected.error().ToString();
  EXPECT_EQ(collected->removed, 1);
  EXPECT_EQ(collected->bytes, orphan->size);
  EXPECT_EQ(collected->kept_young, 1);
  EXPECT_TRUE(blobs.Exists(kept->sha256));
  EXPECT_FALSE(blobs.Exists(orphan->sha256));
  EXPECT_TRUE(blobs.Exists(young->sha256));

  // Once its dataset is deleted, the old blob goes too.
  ASSERT_TRUE((*store)->DeleteDataset(dataset.id).ok());
  EXPECT_EQ(CollectUnreferencedBlobs(**store, blobs)->removed, 1);
  EXPECT_FALSE(blobs.Exists(kept->sha256));
}

}  // namespace
}  // namespace asbuilt::app
