// kill -9 against the real asbuiltd: during an upload, during a running job
// and at the moment a job writes its artifacts. After a restart on the same
// data directory every finished dataset and artifact is intact (SHA-256 of
// the downloaded bytes), the interrupted upload resumes from its
// acknowledged offset, the job re-runs to success, and nothing half-written
// is listed.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "server/storage/sha256.h"
#include "tests/server/running_server.h"
#include "tests/support/test_support.h"

namespace asbuilt::testing {
namespace {

class Durability : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server_.Start()); }

  std::string UploadWhole(const std::string& bytes, const std::string& name) {
    v1::UploadStatus status;
    const grpc::Status st = StreamUpload(*server_.datasets, bytes, name, &status);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return status.dataset().id();
  }

  std::string DownloadDataset(const std::string& id) {
    auto context = CallContext();
    v1::DownloadDatasetRequest request;
    request.set_id(id);
    auto reader = server_.datasets->DownloadDataset(context.get(), request);
    std::string out;
    v1::DataChunk chunk;
    while (reader->Read(&chunk)) out += chunk.data();
    EXPECT_TRUE(reader->Finish().ok());
    return out;
  }

  // Every listed artifact of the job downloads whole and matches its SHA-256.
  void ExpectArtifactsIntact(const std::string& job_id) {
    v1::ListArtifactsRequest list;
    list.set_job_id(job_id);
    v1::ListArtifactsResponse listed;
    auto context = CallContext();
    ASSERT_TRUE(server_.artifacts->ListArtifacts(context.get(), list, &listed).ok());
    for (const auto& a : listed.artifacts()) {
      EXPECT_EQ(a.name().find(".tmp"), std::string::npos) << a.name();
      auto dl_context = CallContext();
      v1::DownloadArtifactRequest request;
      request.set_job_id(job_id);
      request.set_name(a.name());
      auto reader = server_.artifacts->DownloadArtifact(dl_context.get(), request);
      std::string data;
      v1::DataChunk chunk;
      while (reader->Read(&chunk)) data += chunk.data();
      ASSERT_TRUE(reader->Finish().ok()) << a.name();
      EXPECT_EQ(data.size(), a.size_bytes()) << a.name();
      EXPECT_EQ(storage::Sha256Hex(data), a.sha256()) << a.name();
    }
  }

  v1::Job Get(const std::string& id) {
    v1::GetJobRequest request;
    request.set_id(id);
    v1::Job job;
    auto context = CallContext();
    EXPECT_TRUE(server_.jobs->GetJob(context.get(), request, &job).ok());
    return job;
  }

  std::string SubmitPreprocess(const std::string& dataset_id) {
    v1::SubmitJobRequest submit;
    submit.set_type(v1::JOB_TYPE_PREPROCESS);
    submit.add_inputs()->set_dataset_id(dataset_id);
    submit.mutable_params()->mutable_preprocess()->set_remove_outliers(true);
    submit.mutable_params()->mutable_preprocess()->mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
    v1::Job job;
    auto context = CallContext();
    const grpc::Status st = server_.jobs->SubmitJob(context.get(), submit, &job);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return job.id();
  }

  TempDir dir_;
  RunningServer server_{dir_.File("data"), dir_.File("asbuiltd.log"), {"--jobs", "1"}};
};

TEST_F(Durability, KillDuringAnUploadThenResumeFromTheAcknowledgedOffset) {
  const std::string finished_bytes = WriteRoomPly(dir_.File("finished.ply"), 20'000);
  const std::string finished = UploadWhole(finished_bytes, "finished.ply");
  const std::string bytes = WriteRoomPly(dir_.File("big.ply"), 400'000);

  // A client streams 64 kB chunks; the server is killed part-way.
  std::string upload_id;
  std::atomic<uint64_t> sent{0};
  std::thread client([&] {
    v1::UploadStatus status;
    grpc::ClientContext context;
    auto writer = server_.datasets->UploadDataset(&context, &status);
    v1::UploadDatasetRequest header;
    header.mutable_header()->set_name("big.ply");
    header.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
    header.mutable_header()->set_total_size(bytes.size());
    header.mutable_header()->set_sha256(storage::Sha256Hex(bytes));
    if (!writer->Write(header)) return;
    writer->WaitForInitialMetadata();
    const auto& initial = context.GetServerInitialMetadata();
    const auto it = initial.find("asbuilt-upload-id");
    if (it != initial.end()) upload_id.assign(it->second.data(), it->second.size());
    for (size_t at = 0; at < bytes.size(); at += 64 << 10) {
      v1::UploadDatasetRequest chunk;
      chunk.mutable_chunk()->set_offset(at);
      chunk.mutable_chunk()->set_data(bytes.substr(at, 64 << 10));
      if (!writer->Write(chunk)) return;
      sent = at + chunk.chunk().data().size();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    writer->WritesDone();
    (void)writer->Finish();
  });
  while (sent.load() < bytes.size() / 3) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  server_.Kill();
  client.join();
  ASSERT_FALSE(upload_id.empty());
  ASSERT_TRUE(server_.Start());

  v1::GetUploadStatusRequest get;
  get.set_upload_id(upload_id);
  v1::UploadStatus status;
  {
    auto context = CallContext();
    const grpc::Status st = server_.datasets->GetUploadStatus(context.get(), get, &status);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  const uint64_t acknowledged = status.acknowledged_offset();
  EXPECT_GT(acknowledged, 0u);
  EXPECT_LE(acknowledged, sent.load());
  EXPECT_FALSE(status.complete());
  // Resume from the acknowledged offset with CreateUpload's sibling, UploadChunk.
  for (uint64_t at = acknowledged; at < bytes.size(); at += 1 << 20) {
    v1::UploadChunkRequest chunk;
    chunk.set_upload_id(upload_id);
    chunk.mutable_chunk()->set_offset(at);
    chunk.mutable_chunk()->set_data(bytes.substr(at, 1 << 20));
    auto context = CallContext();
    const grpc::Status st = server_.datasets->UploadChunk(context.get(), chunk, &status);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  ASSERT_TRUE(status.complete());
  EXPECT_EQ(status.dataset().sha256(), storage::Sha256Hex(bytes));
  EXPECT_EQ(storage::Sha256Hex(DownloadDataset(status.dataset().id())), storage::Sha256Hex(bytes));
  // What finished before the kill is intact.
  EXPECT_EQ(storage::Sha256Hex(DownloadDataset(finished)), storage::Sha256Hex(finished_bytes));
}

TEST_F(Durability, KillDuringARunningJobThenItRerunsToSuccess) {
  const std::string dataset = UploadWhole(WriteRoomPly(dir_.File("room.ply"), 600'000), "room.ply");
  const std::string job_id = SubmitPreprocess(dataset);
  // Killed once it is well into its work.
  v1::Job job;
  for (int i = 0; i < 6000; ++i) {
    job = Get(job_id);
    if (job.state() == v1::JOB_STATE_RUNNING && job.fraction() > 0.05) break;
    if (job.state() >= v1::JOB_STATE_SUCCEEDED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(job.state(), v1::JOB_STATE_RUNNING) << "the job finished before it could be killed; make it bigger";
  server_.Kill();
  ASSERT_TRUE(server_.Start());
  const v1::Job done = WaitFinal(*server_.jobs, job_id);
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().reason();
  EXPECT_EQ(done.attempts(), 2u);
  bool told = false;
  for (const auto& m : done.messages()) told |= m.text().find("server stopped") != std::string::npos;
  EXPECT_TRUE(told) << "no message about the interruption";
  ExpectArtifactsIntact(job_id);
  EXPECT_EQ(done.output_dataset_ids_size(), 1);
}

TEST_F(Durability, KillWhileAJobWritesItsArtifactsListsNothingHalfWritten) {
  const std::string dataset = UploadWhole(WriteRoomPly(dir_.File("room.ply"), 300'000), "room.ply");
  const std::string job_id = SubmitPreprocess(dataset);
  // As close to the artifact write as polling gets: the first sign of the
  // "write" or "register" stage, or an artifact listed before success.
  std::string seen_stage;
  for (int i = 0; i < 20000; ++i) {
    const v1::Job job = Get(job_id);
    seen_stage = job.stage();
    if (job.stage() == "write" || job.stage() == "register" || job.state() >= v1::JOB_STATE_SUCCEEDED) break;
    if (job.state() == v1::JOB_STATE_RUNNING && job.fraction() > 0.9) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  server_.Kill();
  ASSERT_TRUE(server_.Start());
  // Right after the restart, before the re-run finishes: whatever is listed is whole.
  ExpectArtifactsIntact(job_id);
  const v1::Job done = WaitFinal(*server_.jobs, job_id);
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().reason() << " (killed at stage " << seen_stage << ")";
  ExpectArtifactsIntact(job_id);
  ASSERT_EQ(done.output_dataset_ids_size(), 1) << "killed at stage " << seen_stage;
  // The stored blobs are all whole after a clean stop.
  ASSERT_EQ(server_.Stop(), std::optional<int>(0));
  size_t blobs = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir_.File("data") + "/blobs")) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().parent_path().filename().string() + entry.path().filename().string();
    EXPECT_EQ(storage::Sha256Hex(ReadWholeFile(entry.path().string())), name) << entry.path();
    ++blobs;
  }
  EXPECT_GE(blobs, 3u);  // the upload, the cleaned cloud, the report
}

}  // namespace
}  // namespace asbuilt::testing
