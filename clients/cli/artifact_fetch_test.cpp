// fetch against a scripted in-process server: what a misbehaving or flaky
// server sends must never end up as a wrong or misplaced file.
#include "clients/cli/artifact_fetch.h"

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>

#include "asbuilt/v1/artifacts.grpc.pb.h"
#include "asbuilt/v1/jobs.grpc.pb.h"
#include "clients/cli/client_connection.h"
#include "clients/cli/file_download.h"
#include "server/storage/sha256.h"
#include "tests/support/test_support.h"

namespace asbuilt::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr size_t kChunk = 1000;

class FakeJobs final : public v1::JobService::Service {
 public:
  v1::JobState state = v1::JOB_STATE_SUCCEEDED;
  grpc::Status GetJob(grpc::ServerContext*, const v1::GetJobRequest* request, v1::Job* job) override {
    job->set_id(request->id());
    job->set_state(state);
    return grpc::Status::OK;
  }
};

class FakeArtifacts final : public v1::ArtifactService::Service {
 public:
  std::vector<v1::Artifact> listed;
  std::map<std::string, std::string> bytes;
  uint64_t fail_once_at = 0;     // > 0: the first stream reaching this offset ends UNAVAILABLE
  bool skip_a_chunk = false;     // sends a chunk with a gap before it
  std::mutex mutex;
  std::vector<uint64_t> offsets_requested;

  void Add(const std::string& name, const std::string& content) {
    v1::Artifact artifact;
    artifact.set_name(name);
    artifact.set_size_bytes(content.size());
    artifact.set_sha256(storage::Sha256Hex(content));
    listed.push_back(artifact);
    bytes[name] = content;
  }

  grpc::Status ListArtifacts(grpc::ServerContext*, const v1::ListArtifactsRequest*,
                             v1::ListArtifactsResponse* response) override {
    for (const v1::Artifact& artifact : listed) *response->add_artifacts() = artifact;
    return grpc::Status::OK;
  }

  grpc::Status DownloadArtifact(grpc::ServerContext*, const v1::DownloadArtifactRequest* request,
                                grpc::ServerWriter<v1::DataChunk>* writer) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      offsets_requested.push_back(request->offset());
    }
    const std::string& content = bytes.at(request->name());
    for (uint64_t at = request->offset(); at < content.size(); at += kChunk) {
      if (fail_once_at > 0 && at >= fail_once_at) {
        fail_once_at = 0;
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "scripted drop");
      }
      v1::DataChunk chunk;
      const uint64_t offset = skip_a_chunk && at > 0 ? at + kChunk : at;
      chunk.set_offset(offset);
      chunk.set_data(content.substr(at, kChunk));
      chunk.set_total_size(content.size());
      writer->Write(chunk);
    }
    return grpc::Status::OK;
  }
};

class ArtifactFetchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::ServerBuilder builder;
    builder.RegisterService(&jobs_);
    builder.RegisterService(&artifacts_);
    server_ = builder.BuildAndStart();
    connection_ = std::make_unique<ClientConnection>(server_->InProcessChannel(ClientChannelArguments()), "fake", "",
                                                     std::chrono::seconds(10));
  }
  void TearDown() override { server_->Shutdown(); }

  grpc::Status Fetch(std::vector<FetchedArtifact>* fetched) {
    return FetchJobArtifacts(*connection_, "job_1", out_, ProgressMode::kNever, fetched);
  }

  static std::string Content(size_t size, char seed) {
    std::string content(size, '\0');
    for (size_t i = 0; i < size; ++i) content[i] = static_cast<char>(seed + i * 7 % 251);
    return content;
  }

  FakeJobs jobs_;
  FakeArtifacts artifacts_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<ClientConnection> connection_;
  testing::TempDir dir_;
  std::filesystem::path out_ = dir_.path() / "out";
};

TEST_F(ArtifactFetchTest, WritesEveryArtifactVerifiedAndSkipsThemNextTime) {
  artifacts_.Add("report.json", Content(2500, 'a'));
  artifacts_.Add("cloud.ply", Content(10'000, 'b'));
  artifacts_.Add("empty.txt", "");
  std::vector<FetchedArtifact> fetched;
  ASSERT_TRUE(Fetch(&fetched).ok());
  ASSERT_EQ(fetched.size(), 3u);
  EXPECT_EQ(testing::ReadFile((out_ / "report.json").string()), artifacts_.bytes["report.json"]);
  EXPECT_EQ(testing::ReadFile((out_ / "cloud.ply").string()), artifacts_.bytes["cloud.ply"]);
  EXPECT_TRUE(std::filesystem::exists(out_ / "empty.txt"));
  EXPECT_EQ(std::filesystem::file_size(out_ / "empty.txt"), 0u);
  for (const auto& entry : std::filesystem::directory_iterator(out_)) {
    EXPECT_FALSE(entry.path().filename().string().starts_with('.')) << entry.path();
  }
  const size_t calls = artifacts_.offsets_requested.size();
  ASSERT_TRUE(Fetch(&fetched).ok());
  EXPECT_TRUE(fetched[0].already_present && fetched[1].already_present);
  EXPECT_EQ(artifacts_.offsets_requested.size(), calls);  // nothing downloaded again
}

TEST_F(ArtifactFetchTest, UnsafeOrDuplicateNamesAreRefusedBeforeAnythingIsWritten) {
  for (const char* name : {"../evil.sh", ".bashrc", "a/b.ply", "", "x\ny"}) {
    artifacts_.listed.clear();
    artifacts_.Add("report.json", "{}");
    artifacts_.Add(name, "boom");
    std::vector<FetchedArtifact> fetched;
    grpc::Status status = Fetch(&fetched);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DATA_LOSS) << name;
    EXPECT_THAT(status.error_message(), HasSubstr("not a safe file name")) << name;
    EXPECT_FALSE(std::filesystem::exists(out_)) << name;
    EXPECT_FALSE(std::filesystem::exists(dir_.path() / "evil.sh"));
  }
  artifacts_.listed.clear();
  artifacts_.Add("report.json", "{}");
  artifacts_.Add("report.json", "{}");
  std::vector<FetchedArtifact> fetched;
  EXPECT_THAT(Fetch(&fetched).error_message(), HasSubstr("twice"));
}

TEST_F(ArtifactFetchTest, ADroppedStreamIsResumedFromTheBytesReceived) {
  artifacts_.Add("cloud.ply", Content(10'000, 'c'));
  artifacts_.fail_once_at = 4000;
  std::vector<FetchedArtifact> fetched;
  ASSERT_TRUE(Fetch(&fetched).ok());
  EXPECT_THAT(artifacts_.offsets_requested, ElementsAre(0u, 4000u));
  EXPECT_EQ(testing::ReadFile((out_ / "cloud.ply").string()), artifacts_.bytes["cloud.ply"]);
}

TEST_F(ArtifactFetchTest, APartialFileFromAnEarlierRunIsContinued) {
  artifacts_.Add("cloud.ply", Content(10'000, 'd'));
  std::filesystem::create_directories(out_);
  testing::WriteFile(PartialPathFor(out_ / "cloud.ply").string(), artifacts_.bytes["cloud.ply"].substr(0, 6000));
  std::vector<FetchedArtifact> fetched;
  ASSERT_TRUE(Fetch(&fetched).ok());
  EXPECT_EQ(fetched[0].resumed_from, 6000u);
  EXPECT_THAT(artifacts_.offsets_requested, ElementsAre(6000u));
  EXPECT_EQ(testing::ReadFile((out_ / "cloud.ply").string()), artifacts_.bytes["cloud.ply"]);
  EXPECT_FALSE(std::filesystem::exists(PartialPathFor(out_ / "cloud.ply")));
}

TEST_F(ArtifactFetchTest, ChecksumMismatchKeepsNoFile) {
  artifacts_.Add("cloud.ply", Content(5000, 'e'));
  artifacts_.bytes["cloud.ply"][1234] ^= 1;  // the bytes differ from the listed digest
  std::vector<FetchedArtifact> fetched;
  grpc::Status status = Fetch(&fetched);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DATA_LOSS);
  EXPECT_THAT(status.error_message(), HasSubstr("checksum mismatch"));
  EXPECT_FALSE(std::filesystem::exists(out_ / "cloud.ply"));
  EXPECT_FALSE(std::filesystem::exists(PartialPathFor(out_ / "cloud.ply")));
}

TEST_F(ArtifactFetchTest, SizeMismatchAndGapsAreDataErrors) {
  artifacts_.Add("short.ply", Content(5000, 'f'));
  artifacts_.listed[0].set_size_bytes(6000);
  std::vector<FetchedArtifact> fetched;
  grpc::Status status = Fetch(&fetched);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DATA_LOSS);
  EXPECT_THAT(status.error_message(), HasSubstr("sent 5000 bytes, it listed 6000"));
  EXPECT_FALSE(std::filesystem::exists(out_ / "short.ply"));

  artifacts_.listed.clear();
  artifacts_.Add("gap.ply", Content(5000, 'g'));
  artifacts_.skip_a_chunk = true;
  status = Fetch(&fetched);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DATA_LOSS);
  EXPECT_THAT(status.error_message(), HasSubstr("expected 1000"));
  EXPECT_FALSE(std::filesystem::exists(out_ / "gap.ply"));
}

TEST_F(ArtifactFetchTest, OnlyASucceededJobIsFetched) {
  artifacts_.Add("report.json", "{}");
  jobs_.state = v1::JOB_STATE_RUNNING;
  std::vector<FetchedArtifact> fetched;
  grpc::Status status = Fetch(&fetched);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("job_1 is running"));
  EXPECT_TRUE(artifacts_.offsets_requested.empty());
}

}  // namespace
}  // namespace asbuilt::cli
