// watch against a scripted JobService whose first WatchJob stream drops
// mid-job: the watch reconnects, prints every message exactly once and
// returns the final job.
#include "clients/cli/job_watch.h"

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>

#include "asbuilt/v1/jobs.grpc.pb.h"
#include "clients/cli/client_connection.h"

namespace asbuilt::cli {
namespace {

using ::testing::HasSubstr;

v1::JobMessage Message(const std::string& stage, const std::string& text) {
  v1::JobMessage message;
  message.set_stage(stage);
  message.set_text(text);
  return message;
}

class FakeJobs final : public v1::JobService::Service {
 public:
  std::atomic<int> watch_calls{0};
  bool drop_first = true;

  grpc::Status WatchJob(grpc::ServerContext*, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::JobEvent>* writer) override {
    if (request->id() != "job_1") return grpc::Status(grpc::StatusCode::NOT_FOUND, "job " + request->id() + " not found");
    const int call = watch_calls++;
    v1::JobEvent snapshot;
    snapshot.set_job_id("job_1");
    snapshot.set_state(v1::JOB_STATE_RUNNING);
    snapshot.set_stage("normals");
    snapshot.set_fraction(0.4);
    *snapshot.add_new_messages() = Message("read", "first message");
    *snapshot.add_new_messages() = Message("voxel", "second message");
    if (call > 0) *snapshot.add_new_messages() = Message("normals", "third message");
    writer->Write(snapshot);
    if (call == 0 && drop_first) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "scripted drop");
    v1::JobEvent last;
    last.set_job_id("job_1");
    last.set_state(v1::JOB_STATE_SUCCEEDED);
    last.set_fraction(1.0);
    *last.add_new_messages() = Message("write", "fourth message");
    writer->Write(last);
    return grpc::Status::OK;
  }

  grpc::Status GetJob(grpc::ServerContext*, const v1::GetJobRequest* request, v1::Job* job) override {
    job->set_id(request->id());
    job->set_state(v1::JOB_STATE_SUCCEEDED);
    job->add_artifacts()->set_name("report.json");
    return grpc::Status::OK;
  }
};

class JobWatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::ServerBuilder builder;
    builder.RegisterService(&jobs_);
    server_ = builder.BuildAndStart();
    connection_ = std::make_unique<ClientConnection>(server_->InProcessChannel(ClientChannelArguments()), "fake", "",
                                                     std::chrono::seconds(10));
    options_.progress = ProgressMode::kNever;
  }
  void TearDown() override { server_->Shutdown(); }

  FakeJobs jobs_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<ClientConnection> connection_;
  WatchOptions options_;
};

size_t Count(const std::string& text, const std::string& what) {
  size_t count = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST_F(JobWatchTest, ReconnectsAndPrintsEveryMessageOnce) {
  v1::Job job;
  ::testing::internal::CaptureStderr();
  grpc::Status status = WatchJobToEnd(*connection_, "job_1", options_, &job);
  const std::string printed = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(jobs_.watch_calls, 2);
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(job.artifacts_size(), 1);  // the final job comes from GetJob
  for (const char* text : {"first message", "second message", "third message", "fourth message"}) {
    EXPECT_EQ(Count(printed, text), 1u) << text << " in:\n" << printed;
  }
  EXPECT_THAT(printed, HasSubstr("[info] voxel: second message"));
  EXPECT_LT(printed.find("first"), printed.find("fourth"));
}

TEST_F(JobWatchTest, UnknownJobIsNotFoundWithoutRetrying) {
  v1::Job job;
  grpc::Status status = WatchJobToEnd(*connection_, "job_2", options_, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(jobs_.watch_calls, 0);
}

TEST_F(JobWatchTest, GivesUpAfterTheRetries) {
  options_.max_retries = 0;
  v1::Job job;
  ::testing::internal::CaptureStderr();
  grpc::Status status = WatchJobToEnd(*connection_, "job_1", options_, &job);
  ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(jobs_.watch_calls, 1);
}

TEST(JobWatch, FinalStatesAndMessageFormat) {
  EXPECT_TRUE(IsFinalState(v1::JOB_STATE_SUCCEEDED));
  EXPECT_TRUE(IsFinalState(v1::JOB_STATE_FAILED));
  EXPECT_TRUE(IsFinalState(v1::JOB_STATE_CANCELLED));
  EXPECT_FALSE(IsFinalState(v1::JOB_STATE_RUNNING));
  EXPECT_FALSE(IsFinalState(v1::JOB_STATE_QUEUED));
  v1::JobMessage message = Message("normals", "12 points without neighbours");
  message.set_level(v1::MESSAGE_LEVEL_WARNING);
  EXPECT_EQ(FormatJobMessage(message), "[warning] normals: 12 points without neighbours");
  EXPECT_EQ(FormatJobMessage(Message("", "plain")), "[info] plain");
}

}  // namespace
}  // namespace asbuilt::cli
