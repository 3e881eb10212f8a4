#include "server/views/view_prebuilder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "core/io/cloud_io.h"
#include "server/storage/data_directory.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::views {
namespace {

// A store whose dataset inserts reach a prebuilder, as in the service stack,
// over a real data directory and blob folder.
class ViewPrebuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto dir = storage::DataDirectory::Open(tmp_.path() / "data");
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(*dir);
    blobs_ = std::make_unique<storage::BlobStore>(*dir_);
    storage::SqliteMetadataStoreOptions options;
    options.blob_exists = [this](std::string_view sha) { return blobs_->Exists(sha); };
    options.on_dataset_inserted = [this](const storage::DatasetRecord& d) {
      if (prebuilder_) prebuilder_->Enqueue(d);
    };
    auto store = storage::SqliteMetadataStore::Open(dir_->database_path(), options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(*store);
    cache_ = std::make_unique<ViewCache>(*store_, *blobs_);
    prebuilder_ = std::make_unique<ViewPrebuilder>(*cache_);
  }

  void TearDown() override {
    prebuilder_.reset();
    cache_.reset();
    store_.reset();
  }

  // A georeferenced floor of n x n points 1 cm apart, as PLY bytes.
  std::string FloorPly(int n) {
    PointCloud cloud(Eigen::Vector3d(500000.0, 4000000.0, 100.0));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) cloud.AddGlobal(Eigen::Vector3d(500000.0 + 0.01 * i, 4000000.0 + 0.01 * j, 100.0));
    }
    const std::string path = tmp_.File("floor.ply");
    EXPECT_TRUE(io::WritePointCloud(path, cloud).ok());
    return testing::ReadFile(path);
  }

  storage::DatasetRecord AddDataset(const std::string& id, const std::string& bytes,
                                    storage::DatasetKind kind = storage::DatasetKind::kPointCloud) {
    auto blob = blobs_->PutBytes(bytes);
    EXPECT_TRUE(blob.ok());
    storage::DatasetRecord record;
    record.id = id;
    record.name = "scan.ply";
    record.kind = kind;
    record.files.push_back({"scan.ply", blob->sha256, blob->size, "application/ply"});
    auto inserted = store_->InsertDataset(record);
    EXPECT_TRUE(inserted.ok()) << inserted.error().ToString();
    return record;
  }

  bool ViewRecorded(const storage::DatasetRecord& d) {
    auto entry = store_->GetDerivedBlob(ViewCache::Key(d.files.front().sha256));
    return entry.ok() && entry->has_value() && blobs_->Exists((*entry)->sha256);
  }

  testing::TempDir tmp_;
  std::unique_ptr<storage::DataDirectory> dir_;
  std::unique_ptr<storage::BlobStore> blobs_;
  std::unique_ptr<storage::SqliteMetadataStore> store_;
  std::unique_ptr<ViewCache> cache_;
  std::unique_ptr<ViewPrebuilder> prebuilder_;
};

constexpr const char* kId1 = "ds_00000000000000000000000000000001";
constexpr const char* kId2 = "ds_00000000000000000000000000000002";

TEST_F(ViewPrebuilderTest, ARegisteredCloudGetsItsViewWithoutARequest) {
  const auto d = AddDataset(kId1, FloorPly(100));
  prebuilder_->WaitIdle();
  EXPECT_TRUE(ViewRecorded(d));
  EXPECT_EQ(prebuilder_->built(), 1);
  EXPECT_EQ(cache_->builds(), 1);
  // The first request reads the cached view: no second build.
  bool built_now = true;
  auto view = cache_->Get(d.files.front(), "first open", &built_now);
  ASSERT_TRUE(view.ok()) << view.error().ToString();
  EXPECT_FALSE(built_now);
  EXPECT_EQ((*view)->header.point_count, 10000u);
  EXPECT_EQ(cache_->builds(), 1);
}

TEST_F(ViewPrebuilderTest, OtherKindsAndRepeatedFilesAreNotBuiltAgain) {
  const std::string ply = FloorPly(60);
  AddDataset(kId1, "ISO-10303-21;\nHEADER;ENDSEC;DATA;ENDSEC;END-ISO-10303-21;\n", storage::DatasetKind::kDesignModel);
  const auto a = AddDataset(kId2, ply);
  prebuilder_->WaitIdle();
  // The same bytes registered again (a second upload of one file): cached already.
  AddDataset("ds_00000000000000000000000000000003", ply);
  prebuilder_->WaitIdle();
  EXPECT_TRUE(ViewRecorded(a));
  EXPECT_EQ(cache_->builds(), 1);
  EXPECT_EQ(prebuilder_->failed(), 0);
}

TEST_F(ViewPrebuilderTest, ARequestDuringTheBackgroundBuildWaitsAndNothingIsBuiltTwice) {
  const auto d = AddDataset(kId1, FloorPly(700));  // 490k points: the build takes a moment
  // Asked at once, while the prebuilder is (most likely) building: whichever
  // gets the build, the other waits for it and reuses it.
  bool built_now = false;
  auto view = cache_->Get(d.files.front(), "first open", &built_now);
  ASSERT_TRUE(view.ok()) << view.error().ToString();
  EXPECT_EQ((*view)->header.point_count, 490000u);
  prebuilder_->WaitIdle();
  EXPECT_EQ(cache_->builds(), 1);
  EXPECT_EQ(prebuilder_->built() + (built_now ? 1 : 0), 1);
  EXPECT_EQ(prebuilder_->failed(), 0);
}

TEST_F(ViewPrebuilderTest, ACloudTheReaderRefusesIsReportedAndNotCached) {
  std::string ply = FloorPly(50);
  ply.resize(ply.size() / 2);  // truncated
  const auto d = AddDataset(kId1, ply);
  prebuilder_->WaitIdle();
  EXPECT_EQ(prebuilder_->failed(), 1);
  EXPECT_FALSE(ViewRecorded(d));
  // The request then gets the reader's error with the dataset named.
  bool built_now = false;
  auto view = cache_->Get(d.files.front(), "dataset " + d.id, &built_now);
  ASSERT_FALSE(view.ok());
  EXPECT_NE(view.error().message.find(d.id), std::string::npos) << view.error().message;
}

TEST_F(ViewPrebuilderTest, StoppingDuringABuildLeavesNoCacheEntryAndAFreshBuildWorks) {
  const auto d = AddDataset(kId1, FloorPly(700));
  prebuilder_->Stop();  // cancels the build at its next progress check (or before it started)
  prebuilder_->Enqueue(d);  // ignored once stopped
  // Cancelled (no record) or finished just before (recorded): never a
  // failure, and no half-written view file is left in tmp/.
  EXPECT_EQ(prebuilder_->built(), ViewRecorded(d) ? 1 : 0);
  EXPECT_EQ(prebuilder_->failed(), 0);
  EXPECT_TRUE(std::filesystem::is_empty(dir_->tmp_dir()));
  bool built_now = false;
  auto view = cache_->Get(d.files.front(), "after stop", &built_now);
  ASSERT_TRUE(view.ok()) << view.error().ToString();
  EXPECT_EQ((*view)->header.point_count, 490000u);
  EXPECT_TRUE(ViewRecorded(d));
}

}  // namespace
}  // namespace asbuilt::views
