#include "server/storage/sqlite_metadata_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <set>
#include <string>
#include <unordered_set>

#include "server/storage/safe_names.h"
#include "server/storage/sha256.h"
#include "server/storage/sqlite_schema.h"
#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

// Designated initializers that omit fields trip GCC 12's
// -Wmissing-field-initializers, so tests build requests with these.
// (Built with += : GCC 12 sees a false -Wrestrict in "literal" + std::string.)
std::string Numbered(const char* prefix, int i) {
  std::string name = prefix;
  name += std::to_string(i);
  return name;
}

PageRequest Page(int size, std::string token = "") {
  PageRequest page;
  page.page_size = size;
  page.page_token = std::move(token);
  return page;
}

class SqliteStoreTest : public ::testing::Test {
 protected:
  void SetUp() override { Open(); }
  void Open() {
    store_.reset();
    SqliteMetadataStoreOptions options;
    options.blob_exists = [this](std::string_view sha) { return blobs_.count(std::string(sha)) > 0; };
    options.now_us = [this] { return clock_ += 10; };
    auto store = SqliteMetadataStore::Open(tmp_.path() / "metadata.sqlite3", options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(store.value());
  }
  std::string Blob(const std::string& content) {
    const std::string sha = Sha256Hex(content);
    blobs_.insert(sha);
    return sha;
  }
  DatasetRecord Dataset(const std::string& name, DatasetKind kind = DatasetKind::kPointCloud,
                        const std::string& owner = "") {
    DatasetRecord d;
    d.id = NewId(IdKind::kDataset);
    d.name = name;
    d.kind = kind;
    d.owner = owner;
    d.files.push_back(DatasetFile{name + ".ply", Blob(name), 123, "application/x-ply"});
    d.metadata = std::string("\x08\x01\x00binary", 9);
    return d;
  }

  testing::TempDir tmp_;
  std::unordered_set<std::string> blobs_;
  int64_t clock_ = 1'700'000'000'000'000;
  std::unique_ptr<SqliteMetadataStore> store_;
};

TEST_F(SqliteStoreTest, OpensInWalModeWithSchemaAndFullSync) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((tmp_.path() / "metadata.sqlite3").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT MAX(version) FROM schema_version", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(stmt, 0), LatestSchemaVersion());
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  EXPECT_TRUE(store_->CheckIntegrity().ok());
}

TEST_F(SqliteStoreTest, RefusesADatabaseFromANewerServer) {
  store_.reset();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((tmp_.path() / "metadata.sqlite3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "INSERT INTO schema_version VALUES (999)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  auto store = SqliteMetadataStore::Open(tmp_.path() / "metadata.sqlite3");
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(store.error().message.find("999"), std::string::npos);
}

TEST_F(SqliteStoreTest, RefusesAFileThatIsNotADatabase) {
  store_.reset();
  testing::WriteFile(tmp_.File("garbage.sqlite3"), std::string(8192, 'x'));
  auto store = SqliteMetadataStore::Open(tmp_.path() / "garbage.sqlite3");
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.error().code, ErrorCode::kInvalidData) << store.error().ToString();
  EXPECT_NE(store.error().message.find("garbage.sqlite3"), std::string::npos);
}

TEST_F(SqliteStoreTest, DatasetRoundTripSurvivesReopen) {
  DatasetRecord d = Dataset("Halle Süd");
  d.kind = DatasetKind::kImageSet;
  d.files.push_back(DatasetFile{"IMG_0002.JPG", Blob("img2"), 456, "image/jpeg"});
  auto inserted = store_->InsertDataset(d);
  ASSERT_TRUE(inserted.ok()) << inserted.error().ToString();
  EXPECT_GT(inserted->created_at_us, 0);
  Open();
  auto got = store_->GetDataset(d.id);
  ASSERT_TRUE(got.ok()) << got.error().ToString();
  EXPECT_EQ(got->name, "Halle Süd");
  EXPECT_EQ(got->kind, DatasetKind::kImageSet);
  EXPECT_EQ(got->metadata, d.metadata);
  ASSERT_EQ(got->files.size(), 2u);
  EXPECT_EQ(got->files[1].name, "IMG_0002.JPG");
  EXPECT_EQ(got->files[1].sha256, Sha256Hex("img2"));
  EXPECT_EQ(got->files[1].size, 456u);
  EXPECT_EQ(got->created_at_us, inserted->created_at_us);

  EXPECT_TRUE(store_->RenameDataset(d.id, "renamed").ok());
  EXPECT_EQ(store_->GetDataset(d.id)->name, "renamed");
  EXPECT_EQ(store_->InsertDataset(d).error().code, ErrorCode::kAlreadyExists);
  EXPECT_TRUE(store_->DeleteDataset(d.id).ok());
  EXPECT_EQ(store_->GetDataset(d.id).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->DeleteDataset(d.id).error().code, ErrorCode::kNotFound);
}

TEST_F(SqliteStoreTest, DatasetProvenanceIsStoredAndFiltered) {
  const std::string job = NewId(IdKind::kJob);
  DatasetRecord made = Dataset("cleaned");
  made.source_job_id = job;
  made.source_artifact = "cloud.ply";
  ASSERT_TRUE(store_->InsertDataset(made).ok());
  ASSERT_TRUE(store_->InsertDataset(Dataset("uploaded")).ok());
  Open();
  auto got = store_->GetDataset(made.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->source_job_id, job);
  EXPECT_EQ(got->source_artifact, "cloud.ply");
  DatasetFilter by_job;
  by_job.source_job_id = job;
  auto from_job = store_->ListDatasets(by_job, Page(10));
  ASSERT_TRUE(from_job.ok());
  ASSERT_EQ(from_job->items.size(), 1u);
  EXPECT_EQ(from_job->items[0].id, made.id);
  EXPECT_EQ(store_->ListDatasets({}, Page(10))->items.size(), 2u);

  DatasetRecord bad = Dataset("bad");
  bad.source_job_id = "../job";
  EXPECT_EQ(store_->InsertDataset(bad).error().code, ErrorCode::kInvalidArgument);
  bad.source_job_id = job;
  bad.source_artifact = "../cloud.ply";
  EXPECT_EQ(store_->InsertDataset(bad).error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteStoreTest, DatasetValidation) {
  DatasetRecord bad_name = Dataset("x");
  bad_name.name = "../../etc/passwd";
  EXPECT_EQ(store_->InsertDataset(bad_name).error().code, ErrorCode::kInvalidArgument);
  DatasetRecord bad_id = Dataset("x");
  bad_id.id = "ds_../../x";
  EXPECT_EQ(store_->InsertDataset(bad_id).error().code, ErrorCode::kInvalidArgument);
  DatasetRecord missing_blob = Dataset("x");
  missing_blob.files[0].sha256 = Sha256Hex("never stored");
  auto refused = store_->InsertDataset(missing_blob);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(refused.error().message.find("not stored"), std::string::npos);
  DatasetRecord bad_file = Dataset("x");
  bad_file.files[0].name = "a/b";
  auto bad = store_->InsertDataset(bad_file);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("files[0].name", 0), 0u) << bad.error().message;
  EXPECT_EQ(store_->GetDataset("job_0123456789abcdef0123456789abcdef").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(store_->RenameDataset(NewId(IdKind::kDataset), "ok").error().code, ErrorCode::kNotFound);
}

TEST_F(SqliteStoreTest, ListDatasetsFiltersAndPagesNewestFirst) {
  std::vector<std::string> ids;
  for (int i = 0; i < 25; ++i) {
    auto d = Dataset((i % 2 ? "site-" : "other-") + std::to_string(i), i % 3 ? DatasetKind::kPointCloud : DatasetKind::kDesignModel,
                     i % 5 ? "tok_alice" : "tok_bob");
    ASSERT_TRUE(store_->InsertDataset(d).ok());
    ids.push_back(d.id);
  }
  std::vector<std::string> seen;
  PageRequest page = Page(7);
  int pages = 0;
  do {
    auto result = store_->ListDatasets({}, page);
    ASSERT_TRUE(result.ok()) << result.error().ToString();
    EXPECT_LE(result->items.size(), 7u);
    for (const auto& d : result->items) seen.push_back(d.id);
    page.page_token = result->next_page_token;
    ++pages;
  } while (!page.page_token.empty());
  EXPECT_EQ(pages, 4);
  std::vector<std::string> newest_first(ids.rbegin(), ids.rend());
  EXPECT_EQ(seen, newest_first);

  DatasetFilter by_kind;
  by_kind.kind = DatasetKind::kDesignModel;
  auto models = store_->ListDatasets(by_kind, Page(100));
  ASSERT_TRUE(models.ok());
  EXPECT_EQ(models->items.size(), 9u);  // i = 0, 3, ..., 24
  for (const auto& d : models->items) EXPECT_EQ(d.kind, DatasetKind::kDesignModel);
  DatasetFilter by_prefix;
  by_prefix.name_prefix = "site-";
  auto site = store_->ListDatasets(by_prefix, Page(100));
  EXPECT_EQ(site->items.size(), 12u);
  DatasetFilter by_owner;
  by_owner.owner = "tok_bob";
  auto bob = store_->ListDatasets(by_owner, Page(100));
  EXPECT_EQ(bob->items.size(), 5u);
  DatasetFilter all_three;
  all_three.kind = DatasetKind::kDesignModel;
  all_three.name_prefix = "site-";
  all_three.owner = "tok_alice";
  auto combined = store_->ListDatasets(all_three, Page(100));
  for (const auto& d : combined->items) {
    EXPECT_EQ(d.kind, DatasetKind::kDesignModel);
    EXPECT_EQ(d.name.rfind("site-", 0), 0u);
    EXPECT_EQ(d.owner, "tok_alice");
  }
  EXPECT_EQ(combined->items.size(), 3u);  // i = 3, 9, 21

  EXPECT_EQ(store_->ListDatasets({}, Page(0)).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(store_->ListDatasets({}, Page(1001)).error().code, ErrorCode::kInvalidArgument);
  for (const char* token : {"garbage", "t1.", "t1.12", "t1.-5.ds_0123456789abcdef0123456789abcdef", "t1.5.ds_../x",
                            "s1.5"}) {
    auto bad = store_->ListDatasets({}, Page(5, token));
    ASSERT_FALSE(bad.ok()) << token;
    EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(bad.error().message.rfind("page_token", 0), 0u);
  }
}

TEST_F(SqliteStoreTest, PagingLosesAndRepeatsNothingWhileInserting) {
  // Equal timestamps too: the id breaks ties, so order is still total.
  store_.reset();
  SqliteMetadataStoreOptions options;
  options.now_us = [this] { return (clock_ += 1) / 3; };
  store_ = std::move(SqliteMetadataStore::Open(tmp_.path() / "metadata.sqlite3", options).value());
  std::set<std::string> original;
  for (int i = 0; i < 60; ++i) {
    auto d = Dataset(Numbered("d", i));
    d.files.clear();
    ASSERT_TRUE(store_->InsertDataset(d).ok());
    original.insert(d.id);
  }
  std::multiset<std::string> seen;
  PageRequest page = Page(8);
  int inserted_while_paging = 0;
  do {
    auto result = store_->ListDatasets({}, page);
    ASSERT_TRUE(result.ok());
    for (const auto& d : result->items) seen.insert(d.id);
    for (int k = 0; k < 3; ++k) {  // new datasets arrive between pages
      auto d = Dataset(Numbered("new", inserted_while_paging++));
      d.files.clear();
      ASSERT_TRUE(store_->InsertDataset(d).ok());
    }
    page.page_token = result->next_page_token;
  } while (!page.page_token.empty());
  for (const auto& id : original) EXPECT_EQ(seen.count(id), 1u) << id;
  for (const auto& id : seen) EXPECT_EQ(seen.count(id), 1u) << "repeated " << id;
}

TEST_F(SqliteStoreTest, DatasetInUseByAnUnfinishedJobCannotBeDeleted) {
  auto d = Dataset("in use");
  ASSERT_TRUE(store_->InsertDataset(d).ok());
  JobRecord job;
  job.id = NewId(IdKind::kJob);
  job.type = "preprocess";
  job.input_dataset_ids = {d.id};
  ASSERT_TRUE(store_->InsertJob(job).ok());
  auto refused = store_->DeleteDataset(d.id);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(refused.error().message.find(job.id), std::string::npos);
  ASSERT_TRUE(store_->CancelJob(job.id).ok());
  EXPECT_TRUE(store_->DeleteDataset(d.id).ok());
}

TEST_F(SqliteStoreTest, UploadRecordsAndAcknowledgedOffsets) {
  UploadRecord u;
  u.id = NewId(IdKind::kUpload);
  u.dataset_name = "scan";
  u.file_name = "scan.las";
  u.expected_size = 1000;
  u.expected_sha256 = Sha256Hex("x");
  ASSERT_TRUE(store_->InsertUpload(u).ok());
  EXPECT_EQ(store_->InsertUpload(u).error().code, ErrorCode::kAlreadyExists);
  EXPECT_TRUE(store_->UpdateUploadAcknowledged(u.id, 400).ok());
  EXPECT_TRUE(store_->UpdateUploadAcknowledged(u.id, 300).ok());  // a late, older ack is ignored
  EXPECT_EQ(store_->GetUpload(u.id)->acknowledged_bytes, 400u);
  EXPECT_EQ(store_->UpdateUploadAcknowledged(u.id, 1001).error().code, ErrorCode::kInvalidArgument);
  Open();
  auto got = store_->GetUpload(u.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->acknowledged_bytes, 400u);
  EXPECT_EQ(got->expected_sha256, u.expected_sha256);
  const int64_t later = clock_ + 1'000'000;
  auto stale = store_->ListStaleUploads(later);
  ASSERT_TRUE(stale.ok());
  ASSERT_EQ(stale->size(), 1u);
  EXPECT_TRUE(store_->ListStaleUploads(got->updated_at_us)->empty());
  EXPECT_TRUE(store_->DeleteUpload(u.id).ok());
  EXPECT_EQ(store_->GetUpload(u.id).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->UpdateUploadAcknowledged(u.id, 1).error().code, ErrorCode::kNotFound);
  UploadRecord bad = u;
  bad.file_name = "..";
  EXPECT_EQ(store_->InsertUpload(bad).error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteStoreTest, ArtifactsNeedTheirBlobAndAJobAndAreUniquePerJob) {
  JobRecord job;
  job.id = NewId(IdKind::kJob);
  job.type = "fit_pipes";
  ASSERT_TRUE(store_->InsertJob(job).ok());
  ArtifactRecord a{NewId(IdKind::kArtifact), job.id, "pipes.step", "model/step", Sha256Hex("step"), 4, 0};
  auto missing = store_->AddArtifact(a);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kFailedPrecondition);
  Blob("step");
  ASSERT_TRUE(store_->AddArtifact(a).ok());
  ArtifactRecord same_name = a;
  same_name.id = NewId(IdKind::kArtifact);
  EXPECT_EQ(store_->AddArtifact(same_name).error().code, ErrorCode::kAlreadyExists);
  ArtifactRecord report{NewId(IdKind::kArtifact), job.id, "report.json", "application/json", Blob("{}"), 2, 0};
  ASSERT_TRUE(store_->AddArtifact(report).ok());
  auto listed = store_->ListArtifacts(job.id);
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_EQ((*listed)[0].name, "pipes.step");
  EXPECT_EQ((*listed)[1].sha256, Sha256Hex("{}"));
  EXPECT_EQ(store_->GetArtifact(a.id)->media_type, "model/step");
  ArtifactRecord orphan = report;
  orphan.id = NewId(IdKind::kArtifact);
  orphan.job_id = NewId(IdKind::kJob);
  EXPECT_EQ(store_->AddArtifact(orphan).error().code, ErrorCode::kNotFound);
  ArtifactRecord traversal = report;
  traversal.id = NewId(IdKind::kArtifact);
  traversal.name = "../../../.ssh/authorized_keys";
  EXPECT_EQ(store_->AddArtifact(traversal).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(store_->ListArtifacts(NewId(IdKind::kJob)).error().code, ErrorCode::kNotFound);

  auto d = Dataset("with blob");
  ASSERT_TRUE(store_->InsertDataset(d).ok());
  auto referenced = store_->ListReferencedBlobs();
  ASSERT_TRUE(referenced.ok());
  std::set<std::string> refs(referenced->begin(), referenced->end());
  EXPECT_EQ(refs, (std::set<std::string>{Sha256Hex("step"), Sha256Hex("{}"), d.files[0].sha256}));
}

TEST_F(SqliteStoreTest, ApiTokensStoreOnlyTheHashAndEnforceQuota) {
  const std::string secret = NewApiTokenSecret();
  auto token = store_->AddApiToken("ci runner", secret, 1000);
  ASSERT_TRUE(token.ok()) << token.error().ToString();
  EXPECT_EQ(token->token_sha256, Sha256Hex(secret));
  EXPECT_EQ(store_->AddApiToken("again", secret, 0).error().code, ErrorCode::kAlreadyExists);
  EXPECT_EQ(store_->AddApiToken("short", "abc", 0).error().code, ErrorCode::kInvalidArgument);
  store_.reset();
  // The secret appears nowhere in the database files.
  for (const char* suffix : {"", "-wal"}) {
    const auto path = tmp_.path() / (std::string("metadata.sqlite3") + suffix);
    if (!std::filesystem::exists(path)) continue;
    EXPECT_EQ(testing::ReadFile(path.string()).find(secret), std::string::npos) << path;
  }
  Open();
  auto found = store_->FindApiToken(secret);
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->id, token->id);
  EXPECT_EQ(found->name, "ci runner");
  EXPECT_EQ(store_->FindApiToken(secret + "x").error().code, ErrorCode::kUnauthenticated);
  EXPECT_EQ(store_->FindApiToken("").error().code, ErrorCode::kUnauthenticated);

  EXPECT_TRUE(store_->ChargeQuota(token->id, 600).ok());
  auto over = store_->ChargeQuota(token->id, 401);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(over.error().message.find("600 of 1000"), std::string::npos) << over.error().message;
  EXPECT_TRUE(store_->ChargeQuota(token->id, 400).ok());
  EXPECT_EQ(store_->FindApiToken(secret)->used_bytes, 1000u);
  EXPECT_TRUE(store_->ReleaseQuota(token->id, 5000).ok());  // clamps at zero
  EXPECT_EQ(store_->FindApiToken(secret)->used_bytes, 0u);
  EXPECT_EQ(store_->ChargeQuota(NewId(IdKind::kApiToken), 1).error().code, ErrorCode::kNotFound);

  auto unlimited = store_->AddApiToken("admin", NewApiTokenSecret(), 0);
  ASSERT_TRUE(unlimited.ok());
  EXPECT_TRUE(store_->ChargeQuota(unlimited->id, uint64_t{1} << 50).ok());
  EXPECT_EQ(store_->ListApiTokens()->size(), 2u);
}

}  // namespace
}  // namespace asbuilt::storage
