// The dataset API through a real in-process gRPC server over a real store:
// uploads (stream, chunked, resumed across a restart), metadata from the
// file's header, listing, download, deletion, and the errors of bad uploads.
#include <gtest/gtest.h>

#include "server/app/stack_test_fixture.h"

namespace asbuilt::app {
namespace {

using testing::StackTest;
using testing::WriteFloorPly;

TEST_F(StackTest, StreamedUploadBecomesADatasetWithItsHeaderMetadata) {
  const std::string bytes = WriteFloorPly(tmp_.path() / "floor.ply", 50);
  v1::UploadStatus status;
  const grpc::Status st = Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "Halle 3 floor.ply");
  ASSERT_TRUE(st.ok()) << st.error_message();
  ASSERT_TRUE(status.complete());
  const v1::Dataset& d = status.dataset();
  EXPECT_EQ(d.id().rfind("ds_", 0), 0u);
  EXPECT_EQ(d.name(), "Halle 3 floor.ply");
  EXPECT_EQ(d.kind(), v1::DATASET_KIND_POINT_CLOUD);
  EXPECT_EQ(d.size_bytes(), bytes.size());
  EXPECT_EQ(d.sha256(), storage::Sha256Hex(bytes));
  EXPECT_EQ(d.metadata().format(), "ply");
  const auto& pc = d.metadata().point_cloud();
  EXPECT_EQ(pc.point_count(), 2500u);
  // Georeferenced bounds to the millimetre.
  EXPECT_NEAR(pc.bounds().min().x(), 500000.0, 1e-3);
  EXPECT_NEAR(pc.bounds().min().y(), 4000000.0, 1e-3);
  EXPECT_NEAR(pc.bounds().max().x(), 500000.0 + 20.0 * 49 / 50, 1e-3);
  EXPECT_TRUE(pc.georeferenced());

  auto context = Context();
  v1::GetDatasetRequest get;
  get.set_id(d.id());
  v1::Dataset got;
  ASSERT_TRUE(datasets_->GetDataset(context.get(), get, &got).ok());
  EXPECT_EQ(got.sha256(), d.sha256());
  EXPECT_EQ(got.metadata().point_cloud().point_count(), 2500u);

  // Download, whole and from an offset.
  for (uint64_t offset : {uint64_t{0}, uint64_t{1000}}) {
    auto dl_context = Context();
    v1::DownloadDatasetRequest dl;
    dl.set_id(d.id());
    dl.set_offset(offset);
    auto reader = datasets_->DownloadDataset(dl_context.get(), dl);
    std::string back;
    v1::DataChunk chunk;
    while (reader->Read(&chunk)) {
      EXPECT_EQ(chunk.offset(), offset + back.size());
      EXPECT_EQ(chunk.total_size(), bytes.size());
      back += chunk.data();
    }
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_EQ(back, bytes.substr(offset));
  }
}

TEST_F(StackTest, ChunkedUploadResumesAfterARestartFromTheAcknowledgedOffset) {
  const std::string bytes = WriteFloorPly(tmp_.path() / "floor.ply", 80);
  v1::CreateUploadRequest create;
  create.mutable_header()->set_name("resumed.ply");
  create.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
  create.mutable_header()->set_total_size(bytes.size());
  create.mutable_header()->set_sha256(storage::Sha256Hex(bytes));
  v1::UploadStatus status;
  {
    auto context = Context();
    ASSERT_TRUE(datasets_->CreateUpload(context.get(), create, &status).ok());
  }
  const std::string id = status.upload_id();
  const size_t half = bytes.size() / 2;
  {
    v1::UploadChunkRequest chunk;
    chunk.set_upload_id(id);
    chunk.mutable_chunk()->set_offset(0);
    chunk.mutable_chunk()->set_data(bytes.substr(0, half));
    auto context = Context();
    ASSERT_TRUE(datasets_->UploadChunk(context.get(), chunk, &status).ok());
    EXPECT_EQ(status.acknowledged_offset(), half);
    EXPECT_FALSE(status.complete());
  }
  Restart();
  {
    v1::GetUploadStatusRequest get;
    get.set_upload_id(id);
    auto context = Context();
    ASSERT_TRUE(datasets_->GetUploadStatus(context.get(), get, &status).ok());
    EXPECT_EQ(status.acknowledged_offset(), half);
    EXPECT_TRUE(status.has_expire_time());
  }
  // A resent overlap is harmless; a gap is refused naming the offset.
  {
    v1::UploadChunkRequest gap;
    gap.set_upload_id(id);
    gap.mutable_chunk()->set_offset(half + 10);
    gap.mutable_chunk()->set_data("xx");
    auto context = Context();
    const grpc::Status st = datasets_->UploadChunk(context.get(), gap, &status);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(st.error_message().find(std::to_string(half)), std::string::npos) << st.error_message();
  }
  {
    v1::UploadChunkRequest rest;
    rest.set_upload_id(id);
    rest.mutable_chunk()->set_offset(half - 100);
    rest.mutable_chunk()->set_data(bytes.substr(half - 100));
    auto context = Context();
    ASSERT_TRUE(datasets_->UploadChunk(context.get(), rest, &status).ok());
  }
  ASSERT_TRUE(status.complete());
  EXPECT_EQ(status.dataset().sha256(), storage::Sha256Hex(bytes));
  EXPECT_EQ(status.dataset().metadata().point_cloud().point_count(), 6400u);
  // The upload is gone once it became a dataset.
  v1::GetUploadStatusRequest again;
  again.set_upload_id(id);
  auto context = Context();
  EXPECT_EQ(datasets_->GetUploadStatus(context.get(), again, &status).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(StackTest, BadUploadsGetTheirStatusCodeAndLeaveNothingListed) {
  const std::string bytes = WriteFloorPly(tmp_.path() / "floor.ply", 20);
  v1::UploadStatus status;
  // Wrong declared hash.
  {
    auto context = Context();
    auto writer = datasets_->UploadDataset(context.get(), &status);
    v1::UploadDatasetRequest header;
    header.mutable_header()->set_name("x.ply");
    header.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
    header.mutable_header()->set_total_size(bytes.size());
    header.mutable_header()->set_sha256(storage::Sha256Hex("something else"));
    writer->Write(header);
    v1::UploadDatasetRequest chunk;
    chunk.mutable_chunk()->set_data(bytes);
    writer->Write(chunk);
    writer->WritesDone();
    const grpc::Status st = writer->Finish();
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(st.error_message().find("declared"), std::string::npos) << st.error_message();
  }
  // A point cloud declared as a design model.
  EXPECT_EQ(Upload(bytes, v1::DATASET_KIND_DESIGN_MODEL, &status, "model.ifc").error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Garbage declared as a point cloud.
  const grpc::Status garbage = Upload(std::string(5000, 'q'), v1::DATASET_KIND_POINT_CLOUD, &status, "junk.ply");
  EXPECT_EQ(garbage.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(garbage.error_message().find("junk.ply"), std::string::npos) << garbage.error_message();
  // Bytes beyond the declared size.
  {
    auto context = Context();
    auto writer = datasets_->UploadDataset(context.get(), &status);
    v1::UploadDatasetRequest header;
    header.mutable_header()->set_name("short.ply");
    header.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
    header.mutable_header()->set_total_size(10);
    writer->Write(header);
    v1::UploadDatasetRequest chunk;
    chunk.mutable_chunk()->set_data(std::string(11, 'a'));
    writer->Write(chunk);
    writer->WritesDone();
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  // Header problems name the field.
  for (auto [name, kind, size] : {std::tuple{"../../etc/passwd", v1::DATASET_KIND_POINT_CLOUD, uint64_t{10}},
                                  std::tuple{"ok.ply", v1::DATASET_KIND_UNSPECIFIED, uint64_t{10}},
                                  std::tuple{"ok.ply", v1::DATASET_KIND_POINT_CLOUD, uint64_t{0}}}) {
    v1::CreateUploadRequest create;
    create.mutable_header()->set_name(name);
    create.mutable_header()->set_kind(kind);
    create.mutable_header()->set_total_size(size);
    auto context = Context();
    const grpc::Status st = datasets_->CreateUpload(context.get(), create, &status);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << name;
    EXPECT_EQ(st.error_message().rfind("header.", 0), 0u) << st.error_message();
  }
  {
    v1::CreateUploadRequest huge;
    huge.mutable_header()->set_name("huge.las");
    huge.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
    huge.mutable_header()->set_total_size(uint64_t{1} << 50);
    auto context = Context();
    EXPECT_EQ(datasets_->CreateUpload(context.get(), huge, &status).error_code(),
              grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  // Unknown and malformed ids.
  for (const char* id : {"ds_00000000000000000000000000000000", "../etc", ""}) {
    v1::GetDatasetRequest get;
    get.set_id(id);
    v1::Dataset d;
    auto context = Context();
    const auto code = datasets_->GetDataset(context.get(), get, &d).error_code();
    EXPECT_TRUE(code == grpc::StatusCode::NOT_FOUND || code == grpc::StatusCode::INVALID_ARGUMENT) << id;
  }
  v1::ListDatasetsRequest list;
  v1::ListDatasetsResponse listed;
  auto context = Context();
  ASSERT_TRUE(datasets_->ListDatasets(context.get(), list, &listed).ok());
  EXPECT_EQ(listed.datasets_size(), 0);
}

TEST_F(StackTest, ListingPagesFiltersAndDeletes) {
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(UploadCloud("site-" + std::to_string(i) + ".ply", 10));
  ids.push_back(UploadCloud("other.ply", 10));
  std::vector<std::string> seen;
  v1::ListDatasetsRequest request;
  request.set_page_size(2);
  request.set_name_prefix("site-");
  while (true) {
    v1::ListDatasetsResponse page;
    auto context = Context();
    ASSERT_TRUE(datasets_->ListDatasets(context.get(), request, &page).ok());
    for (const auto& d : page.datasets()) seen.push_back(d.id());
    if (page.next_page_token().empty()) break;
    request.set_page_token(page.next_page_token());
  }
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_EQ(seen.front(), ids[4]);  // newest first
  {
    v1::ListDatasetsRequest bad;
    bad.set_page_size(5000);
    v1::ListDatasetsResponse page;
    auto context = Context();
    EXPECT_EQ(datasets_->ListDatasets(context.get(), bad, &page).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  {
    v1::ListDatasetsRequest by_kind;
    by_kind.set_kind(v1::DATASET_KIND_IMAGE_SET);
    v1::ListDatasetsResponse page;
    auto context = Context();
    ASSERT_TRUE(datasets_->ListDatasets(context.get(), by_kind, &page).ok());
    EXPECT_EQ(page.datasets_size(), 0);
  }
  v1::DeleteDatasetRequest del;
  del.set_id(ids[0]);
  v1::DeleteDatasetResponse deleted;
  {
    auto context = Context();
    ASSERT_TRUE(datasets_->DeleteDataset(context.get(), del, &deleted).ok());
  }
  auto context = Context();
  EXPECT_EQ(datasets_->DeleteDataset(context.get(), del, &deleted).error_code(), grpc::StatusCode::NOT_FOUND);
}

class TokenStackTest : public StackTest {
 protected:
  StackOptions Options() override {
    StackOptions options = StackTest::Options();
    options.require_token = true;
    return options;
  }
};

constexpr const char* kAlice = "abt_alice_0123456789abcdef0123456789abcdef";
constexpr const char* kBob = "abt_bob_0123456789abcdef0123456789abcdef";

TEST_F(TokenStackTest, TokensAreRequiredScopeRecordsAndEnforceQuota) {
  auto alice = stack_->store().AddApiToken("alice", kAlice, 0);
  auto bob = stack_->store().AddApiToken("bob", kBob, 30'000);
  ASSERT_TRUE(alice.ok() && bob.ok());
  const std::string bytes = WriteFloorPly(tmp_.path() / "floor.ply", 30);
  v1::UploadStatus status;
  const grpc::Status anonymous = Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status);
  EXPECT_EQ(anonymous.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(anonymous.error_message().find("token"), std::string::npos);
  EXPECT_EQ(Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "a.ply", "abt_wrong").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  ASSERT_TRUE(Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "a.ply", kAlice).ok());
  const std::string alice_dataset = status.dataset().id();

  // Bob cannot see Alice's dataset, not even that it exists.
  v1::GetDatasetRequest get;
  get.set_id(alice_dataset);
  v1::Dataset d;
  auto bob_context = Context(kBob);
  EXPECT_EQ(datasets_->GetDataset(bob_context.get(), get, &d).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::ListDatasetsResponse listed;
  auto bob_list = Context(kBob);
  ASSERT_TRUE(datasets_->ListDatasets(bob_list.get(), v1::ListDatasetsRequest(), &listed).ok());
  EXPECT_EQ(listed.datasets_size(), 0);

  // Bob's quota of 30 kB holds one small upload, not two.
  ASSERT_LT(bytes.size(), 30'000u);
  ASSERT_GT(bytes.size() * 2, 30'000u);
  ASSERT_TRUE(Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "b1.ply", kBob).ok());
  const std::string bob_dataset = status.dataset().id();
  EXPECT_EQ(Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "b2.ply", kBob).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  // Deleting gives the quota back.
  v1::DeleteDatasetRequest del;
  del.set_id(bob_dataset);
  v1::DeleteDatasetResponse deleted;
  auto del_context = Context(kBob);
  ASSERT_TRUE(datasets_->DeleteDataset(del_context.get(), del, &deleted).ok());
  EXPECT_TRUE(Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, "b3.ply", kBob).ok());

  // Health needs no token (probes).
  v1::HealthCheckResponse health;
  auto health_context = Context();
  EXPECT_TRUE(health_->Check(health_context.get(), v1::HealthCheckRequest(), &health).ok());
}

}  // namespace
}  // namespace asbuilt::app
