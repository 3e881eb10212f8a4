// upload against a scripted in-process DatasetService that keeps uploads
// the way the real one does (acknowledged offset, resume by id), drops
// streams on request and forgets uploads (expiry).
#include "clients/cli/dataset_upload.h"

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "asbuilt/v1/datasets.grpc.pb.h"
#include "clients/cli/client_connection.h"
#include "server/storage/sha256.h"
#include "tests/support/test_support.h"

namespace asbuilt::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct FakeUpload {
  v1::UploadHeader header;
  std::string received;
};

class FakeDatasets final : public v1::DatasetService::Service {
 public:
  std::mutex mutex;
  std::map<std::string, FakeUpload> uploads;
  int next_id = 1;
  uint64_t drop_at = 0;       // > 0: a stream that has this many bytes ends UNAVAILABLE
  int drops_left = 0;         // how many times
  std::vector<std::string> stream_upload_ids;  // the header's upload_id of each stream
  std::vector<uint64_t> first_chunk_offsets;   // of each stream that sent a chunk

  grpc::Status UploadDataset(grpc::ServerContext* context, grpc::ServerReader<v1::UploadDatasetRequest>* reader,
                             v1::UploadStatus* response) override {
    v1::UploadDatasetRequest request;
    if (!reader->Read(&request) || !request.has_header()) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "header");
    std::lock_guard<std::mutex> lock(mutex);
    std::string id = request.header().upload_id();
    stream_upload_ids.push_back(id);
    if (id.empty()) {
      id = "up_" + std::to_string(next_id++);
      uploads[id].header = request.header();
    } else if (!uploads.count(id)) {
      return grpc::Status(grpc::StatusCode::NOT_FOUND, "upload " + id + " not found");
    }
    FakeUpload& upload = uploads[id];
    context->AddInitialMetadata("asbuilt-upload-id", id);
    reader->SendInitialMetadata();
    bool first = true;
    while (upload.received.size() < upload.header.total_size() && reader->Read(&request)) {
      const v1::DataChunk& chunk = request.chunk();
      if (first) first_chunk_offsets.push_back(chunk.offset());
      first = false;
      if (chunk.offset() > upload.received.size()) {
        return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, "next offset " + std::to_string(upload.received.size()));
      }
      const uint64_t overlap = upload.received.size() - chunk.offset();
      if (overlap < chunk.data().size()) upload.received += chunk.data().substr(overlap);
      if (drops_left > 0 && upload.received.size() >= drop_at) {
        --drops_left;
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "scripted drop");
      }
    }
    Fill(id, upload, response);
    return grpc::Status::OK;
  }

  grpc::Status GetUploadStatus(grpc::ServerContext*, const v1::GetUploadStatusRequest* request,
                               v1::UploadStatus* response) override {
    std::lock_guard<std::mutex> lock(mutex);
    auto found = uploads.find(request->upload_id());
    if (found == uploads.end()) return grpc::Status(grpc::StatusCode::NOT_FOUND, "gone");
    Fill(found->first, found->second, response);
    return grpc::Status::OK;
  }

 private:
  static void Fill(const std::string& id, const FakeUpload& upload, v1::UploadStatus* response) {
    response->set_upload_id(id);
    response->set_acknowledged_offset(upload.received.size());
    response->set_total_size(upload.header.total_size());
    const bool complete = upload.received.size() == upload.header.total_size() &&
                          storage::Sha256Hex(upload.received) == upload.header.sha256();
    response->set_complete(complete);
    if (complete) {
      response->mutable_dataset()->set_id("ds_" + id.substr(3));
      response->mutable_dataset()->set_sha256(storage::Sha256Hex(upload.received));
      response->mutable_dataset()->set_size_bytes(upload.received.size());
    }
  }
};

class DatasetUploadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::ServerBuilder builder;
    builder.RegisterService(&datasets_);
    server_ = builder.BuildAndStart();
    connection_ = std::make_unique<ClientConnection>(server_->InProcessChannel(ClientChannelArguments()), "fake", "",
                                                     std::chrono::seconds(10));
    content_.resize(10'000);
    for (size_t i = 0; i < content_.size(); ++i) content_[i] = static_cast<char>(i * 31 % 253);
    testing::WriteFile(file_.string(), content_);
    options_.file = file_;
    options_.kind = v1::DATASET_KIND_POINT_CLOUD;
    options_.progress = ProgressMode::kNever;
    options_.chunk_bytes = 1024;
  }
  void TearDown() override { server_->Shutdown(); }

  grpc::Status Upload(UploadOutcome* outcome) { return UploadDatasetFile(*connection_, resume_, options_, outcome); }

  FakeDatasets datasets_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<ClientConnection> connection_;
  testing::TempDir dir_;
  std::filesystem::path file_ = dir_.path() / "scan.ply";
  std::string content_;
  ResumeStore resume_{dir_.path() / "resume"};
  UploadOptions options_;
};

TEST_F(DatasetUploadTest, SendsTheFileInChunksAndForgetsTheResumeRecord) {
  UploadOutcome outcome;
  ASSERT_TRUE(Upload(&outcome).ok());
  EXPECT_EQ(outcome.dataset.sha256(), storage::Sha256Hex(content_));
  EXPECT_EQ(outcome.resumed_from, 0u);
  EXPECT_EQ(datasets_.uploads["up_1"].received, content_);
  EXPECT_EQ(datasets_.uploads["up_1"].header.name(), "scan.ply");  // the file's name by default
  EXPECT_EQ(datasets_.uploads["up_1"].header.sha256(), storage::Sha256Hex(content_));
  EXPECT_FALSE(resume_.Load(storage::Sha256Hex(content_)).has_value());
}

TEST_F(DatasetUploadTest, ADroppedStreamContinuesFromTheAcknowledgedOffset) {
  datasets_.drop_at = 4096;
  datasets_.drops_left = 1;
  UploadOutcome outcome;
  ASSERT_TRUE(Upload(&outcome).ok());
  EXPECT_THAT(datasets_.stream_upload_ids, ElementsAre("", "up_1"));
  EXPECT_THAT(datasets_.first_chunk_offsets, ElementsAre(0u, 4096u));
  EXPECT_EQ(datasets_.uploads["up_1"].received, content_);
}

TEST_F(DatasetUploadTest, GivingUpKeepsTheRecordAndTheNextRunContinues) {
  datasets_.drop_at = 3072;
  datasets_.drops_left = 2;
  options_.max_retries = 1;
  UploadOutcome outcome;
  grpc::Status status = Upload(&outcome);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  std::optional<ResumeRecord> record = resume_.Load(storage::Sha256Hex(content_));
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->upload_id, "up_1");
  EXPECT_EQ(record->server, "fake");

  ASSERT_TRUE(Upload(&outcome).ok());  // "run the same command again"
  // Dropped at 3072, retried once (dropped again after one more chunk).
  EXPECT_EQ(outcome.resumed_from, 4096u);
  EXPECT_EQ(datasets_.stream_upload_ids.back(), "up_1");
  EXPECT_EQ(datasets_.uploads.size(), 1u);  // no second upload was created
  EXPECT_EQ(datasets_.uploads["up_1"].received, content_);
  EXPECT_FALSE(resume_.Load(storage::Sha256Hex(content_)).has_value());
}

TEST_F(DatasetUploadTest, ARecordForAnotherServerOrNameIsNotUsed) {
  const std::string sha = storage::Sha256Hex(content_);
  datasets_.uploads["up_9"].header.set_total_size(content_.size());
  datasets_.uploads["up_9"].received = content_.substr(0, 5000);
  ASSERT_TRUE(resume_.Save({sha, "up_9", "elsewhere:50051", content_.size(), "point_cloud", "scan.ply", ""}).ok());
  UploadOutcome outcome;
  ASSERT_TRUE(Upload(&outcome).ok());
  EXPECT_EQ(datasets_.stream_upload_ids.front(), "");  // a fresh upload
  EXPECT_EQ(outcome.resumed_from, 0u);
}

TEST_F(DatasetUploadTest, AnUploadTheServerForgotStartsOver) {
  const std::string sha = storage::Sha256Hex(content_);
  ASSERT_TRUE(resume_.Save({sha, "up_gone", "fake", content_.size(), "point_cloud", "scan.ply", ""}).ok());
  UploadOutcome outcome;
  ASSERT_TRUE(Upload(&outcome).ok());
  EXPECT_THAT(datasets_.stream_upload_ids, ElementsAre(""));
  EXPECT_EQ(outcome.dataset.sha256(), sha);
}

TEST_F(DatasetUploadTest, AlreadyCompleteUploadIsNotSentAgain) {
  const std::string sha = storage::Sha256Hex(content_);
  datasets_.uploads["up_5"].header.set_total_size(content_.size());
  datasets_.uploads["up_5"].header.set_sha256(sha);
  datasets_.uploads["up_5"].received = content_;
  ASSERT_TRUE(resume_.Save({sha, "up_5", "fake", content_.size(), "point_cloud", "scan.ply", ""}).ok());
  UploadOutcome outcome;
  ASSERT_TRUE(Upload(&outcome).ok());
  EXPECT_TRUE(datasets_.stream_upload_ids.empty());
  EXPECT_EQ(outcome.dataset.id(), "ds_5");
}

TEST_F(DatasetUploadTest, LocalFileProblemsNameTheFile) {
  UploadOutcome outcome;
  options_.file = dir_.path() / "missing.ply";
  grpc::Status status = Upload(&outcome);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("missing.ply"));
  testing::WriteFile(dir_.File("empty.ply"), "");
  options_.file = dir_.path() / "empty.ply";
  status = Upload(&outcome);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("empty.ply: the file is empty"));
  options_.file = dir_.path();
  EXPECT_EQ(Upload(&outcome).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(datasets_.stream_upload_ids.empty());
}

TEST(DatasetKinds, NamesRoundTrip) {
  v1::DatasetKind kind;
  ASSERT_TRUE(ParseDatasetKind("image_set", &kind).ok());
  EXPECT_EQ(kind, v1::DATASET_KIND_IMAGE_SET);
  EXPECT_EQ(DatasetKindName(v1::DATASET_KIND_PIPE_CATALOG), "pipe_catalog");
  grpc::Status status = ParseDatasetKind("mesh", &kind);
  EXPECT_THAT(status.error_message(), HasSubstr("point_cloud, image_set, design_model, pipe_catalog"));
  EXPECT_FALSE(ParseDatasetKind("unspecified", &kind).ok());
}

}  // namespace
}  // namespace asbuilt::cli
