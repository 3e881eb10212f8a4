#include "server/jobs/scheduler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/storage/data_directory.h"
#include "server/storage/safe_names.h"
#include "server/storage/sha256.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::jobs {
namespace {

using storage::JobRecord;
using storage::JobState;
using namespace std::chrono_literals;

// Generous: only a broken scheduler makes a wait run this long.
constexpr auto kWaitLimit = 60s;

// What the test handlers share with the test body.
struct Observed {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::string> order;  // job ids in the order "record" ran them
  int in_flight = 0;               // "gate" jobs running now
  int max_in_flight = 0;
  bool gate_open = false;
};

// Writes the job's params as one artifact and a file as another.
class WriteReportHandler : public JobHandler {
 public:
  explicit WriteReportHandler(std::filesystem::path scratch) : scratch_(std::move(scratch)) {}
  std::string_view type() const override { return "write_report"; }
  Status Run(JobContext& ctx) override {
    if (!ctx.progress().Update("write", 0.5)) return MakeError(ErrorCode::kCancelled, "cancelled");
    auto params = ctx.WriteArtifact("params.bin", "application/octet-stream", ctx.job().params);
    if (!params.ok()) return params.error();
    const auto file = scratch_ / (ctx.job().id + ".json");
    testing::WriteFile(file.string(), "{\"job\":\"" + ctx.job().id + "\"}");
    auto report = ctx.WriteArtifactFile("report.json", "application/json", file);
    if (!report.ok()) return report.error();
    return ctx.AddMessage(storage::MessageLevel::kInfo, "wrote 2 artifacts");
  }

 private:
  std::filesystem::path scratch_;
};

class BrokenInputHandler : public JobHandler {
 public:
  std::string_view type() const override { return "broken_input"; }
  Status Run(JobContext&) override { return MakeError(ErrorCode::kInvalidData, "scan.las: byte 812: bad header"); }
};

// Runs until its progress reports a cancel (or the scheduler stops).
class SpinHandler : public JobHandler {
 public:
  std::string_view type() const override { return "spin"; }
  Status Run(JobContext& ctx) override {
    const auto deadline = std::chrono::steady_clock::now() + kWaitLimit;
    while (ctx.progress().Update("spin", 0.5)) {
      if (std::chrono::steady_clock::now() > deadline) return MakeError(ErrorCode::kInternal, "never cancelled");
      std::this_thread::sleep_for(1ms);
    }
    return MakeError(ErrorCode::kCancelled, "spin: cancelled");
  }
};

class ThrowingHandler : public JobHandler {
 public:
  std::string_view type() const override { return "throws"; }
  Status Run(JobContext&) override { throw std::runtime_error("boom"); }
};

class RecordHandler : public JobHandler {
 public:
  explicit RecordHandler(Observed& seen) : seen_(seen) {}
  std::string_view type() const override { return "record"; }
  Status Run(JobContext& ctx) override {
    std::lock_guard lock(seen_.mutex);
    seen_.order.push_back(ctx.job().id);
    seen_.changed.notify_all();
    return Status::Ok();
  }

 private:
  Observed& seen_;
};

// Holds the job running until the test opens the gate.
class GateHandler : public JobHandler {
 public:
  explicit GateHandler(Observed& seen) : seen_(seen) {}
  std::string_view type() const override { return "gate"; }
  Status Run(JobContext&) override {
    std::unique_lock lock(seen_.mutex);
    ++seen_.in_flight;
    seen_.max_in_flight = std::max(seen_.max_in_flight, seen_.in_flight);
    seen_.changed.notify_all();
    const bool opened = seen_.changed.wait_for(lock, kWaitLimit, [&] { return seen_.gate_open; });
    --seen_.in_flight;
    if (!opened) return MakeError(ErrorCode::kInternal, "gate never opened");
    return Status::Ok();
  }

 private:
  Observed& seen_;
};

class SchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto dir = storage::DataDirectory::Open(tmp_.path() / "data", {.min_free_bytes = 0});
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(dir.value());
    blobs_ = std::make_unique<storage::BlobStore>(*dir_);
    OpenStore();
    std::filesystem::create_directories(tmp_.path() / "scratch");
    ASSERT_TRUE(registry_.Register(std::make_unique<WriteReportHandler>(tmp_.path() / "scratch")).ok());
    ASSERT_TRUE(registry_.Register(std::make_unique<BrokenInputHandler>()).ok());
    ASSERT_TRUE(registry_.Register(std::make_unique<SpinHandler>()).ok());
    ASSERT_TRUE(registry_.Register(std::make_unique<ThrowingHandler>()).ok());
    ASSERT_TRUE(registry_.Register(std::make_unique<RecordHandler>(seen_)).ok());
    ASSERT_TRUE(registry_.Register(std::make_unique<GateHandler>(seen_)).ok());
  }
  void TearDown() override {
    OpenGate();  // lets a gated job finish if a test failed early
    scheduler_.reset();
  }
  void OpenStore() {
    store_.reset();
    storage::SqliteMetadataStoreOptions options;
    options.blob_exists = [this](std::string_view sha) { return blobs_->Exists(sha); };
    auto store = storage::SqliteMetadataStore::Open(dir_->database_path(), options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(store.value());
  }
  void StartScheduler(int workers, std::chrono::milliseconds poll = 20ms) {
    SchedulerOptions options;
    options.concurrent_jobs = workers;
    options.threads_per_job = 2;
    options.poll_interval = poll;
    options.progress_interval = 5ms;
    scheduler_ = std::make_unique<Scheduler>(*store_, *blobs_, registry_, options);
    auto st = scheduler_->Start();
    ASSERT_TRUE(st.ok()) << st.error().ToString();
  }
  std::string Submit(std::string type, int priority = 0, std::vector<std::string> deps = {},
                     std::string params = "") {
    JobRecord job;
    job.id = storage::NewId(storage::IdKind::kJob);
    job.type = std::move(type);
    job.priority = priority;
    job.depends_on = std::move(deps);
    job.params = std::move(params);
    auto inserted = store_->InsertJob(job);
    EXPECT_TRUE(inserted.ok()) << inserted.error().ToString();
    if (scheduler_) scheduler_->Wake();
    return job.id;
  }
  JobRecord Job(const std::string& id) {
    auto job = store_->GetJob(id);
    EXPECT_TRUE(job.ok()) << job.error().ToString();
    return job.ok() ? job.value() : JobRecord{};
  }
  // Polls until `done` holds; false after kWaitLimit.
  static bool WaitFor(const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + kWaitLimit;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(2ms);
    }
    return true;
  }
  bool WaitForState(const std::string& id, JobState state) {
    return WaitFor([&] { return Job(id).state == state; });
  }
  bool WaitForInFlight(int n) {
    std::unique_lock lock(seen_.mutex);
    return seen_.changed.wait_for(lock, kWaitLimit, [&] { return seen_.in_flight == n; });
  }
  void OpenGate() {
    std::lock_guard lock(seen_.mutex);
    seen_.gate_open = true;
    seen_.changed.notify_all();
  }
  std::vector<std::string> Order() {
    std::lock_guard lock(seen_.mutex);
    return seen_.order;
  }
  bool HasMessage(const std::string& id, const std::string& part) {
    auto messages = store_->ListJobMessages(id, 0, 100);
    EXPECT_TRUE(messages.ok());
    for (const auto& m : *messages) {
      if (m.text.find(part) != std::string::npos) return true;
    }
    return false;
  }

  testing::TempDir tmp_;
  std::unique_ptr<storage::DataDirectory> dir_;
  std::unique_ptr<storage::BlobStore> blobs_;
  std::unique_ptr<storage::SqliteMetadataStore> store_;
  Observed seen_;
  HandlerRegistry registry_;
  std::unique_ptr<Scheduler> scheduler_;
};

TEST_F(SchedulerTest, SucceededJobListsArtifactsWhoseBlobsVerify) {
  StartScheduler(1);
  const std::string params("\x0a\x03" "abc\x00\xff", 7);
  const std::string id = Submit("write_report", 0, {}, params);
  ASSERT_TRUE(WaitForState(id, JobState::kSucceeded)) << storage::JobStateName(Job(id).state);
  auto artifacts = store_->ListArtifacts(id);
  ASSERT_TRUE(artifacts.ok());
  ASSERT_EQ(artifacts->size(), 2u);
  for (const auto& artifact : *artifacts) {
    EXPECT_TRUE(blobs_->Verify(artifact.sha256).ok()) << artifact.name;
    auto reader = blobs_->Open(artifact.sha256);
    ASSERT_TRUE(reader.ok());
    std::string content(reader->size(), '\0');
    ASSERT_EQ(*reader->ReadAt(0, content.data(), content.size()), content.size());
    EXPECT_EQ(artifact.size, content.size());
    if (artifact.name == "params.bin") {
      EXPECT_EQ(content, params);  // the handler saw the exact params bytes
      EXPECT_EQ(artifact.media_type, "application/octet-stream");
    } else {
      EXPECT_EQ(artifact.name, "report.json");
      EXPECT_EQ(content, "{\"job\":\"" + id + "\"}");
    }
  }
  EXPECT_TRUE(HasMessage(id, "wrote 2 artifacts"));
  EXPECT_DOUBLE_EQ(Job(id).fraction, 1.0);
}

TEST_F(SchedulerTest, HandlerErrorIsStoredAsTheFailureReason) {
  StartScheduler(1);
  const std::string id = Submit("broken_input");
  ASSERT_TRUE(WaitForState(id, JobState::kFailed));
  const JobRecord job = Job(id);
  ASSERT_TRUE(job.error.has_value());
  EXPECT_EQ(job.error->code, ErrorCode::kInvalidData);
  EXPECT_EQ(job.error->message, "scan.las: byte 812: bad header");
}

TEST_F(SchedulerTest, UnknownJobTypeFailsWithAClearReason) {
  StartScheduler(1);
  const std::string id = Submit("no_such_type");
  ASSERT_TRUE(WaitForState(id, JobState::kFailed));
  const JobRecord job = Job(id);
  ASSERT_TRUE(job.error.has_value());
  EXPECT_EQ(job.error->code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(job.error->message, "job type 'no_such_type' has no handler on this server");
}

TEST_F(SchedulerTest, ExceptionFailsTheJobAndTheWorkerLivesOn) {
  StartScheduler(1);
  const std::string thrower = Submit("throws", 10);
  const std::string after = Submit("record", 0);
  ASSERT_TRUE(WaitForState(after, JobState::kSucceeded));  // the one worker survived
  const JobRecord job = Job(thrower);
  ASSERT_EQ(job.state, JobState::kFailed);
  ASSERT_TRUE(job.error.has_value());
  EXPECT_EQ(job.error->ToString(), "internal: handler 'throws' threw: boom");
}

TEST_F(SchedulerTest, CancelStopsARunningJobCooperatively) {
  StartScheduler(1);
  const std::string id = Submit("spin");
  ASSERT_TRUE(WaitFor([&] { return Job(id).stage == "spin"; }));  // running and reporting
  EXPECT_DOUBLE_EQ(Job(id).fraction, 0.5);
  auto requested = store_->CancelJob(id);
  ASSERT_TRUE(requested.ok());
  ASSERT_TRUE(WaitForState(id, JobState::kCancelled)) << storage::JobStateName(Job(id).state);
  const JobRecord job = Job(id);
  ASSERT_TRUE(job.error.has_value());
  EXPECT_EQ(job.error->code, ErrorCode::kCancelled);
  EXPECT_EQ(job.error->message, "cancelled by request while running");
  const std::string next = Submit("record");  // the worker is free again
  EXPECT_TRUE(WaitForState(next, JobState::kSucceeded));
}

TEST_F(SchedulerTest, DependentJobWaitsUntilItsDependencySucceeds) {
  StartScheduler(2);
  const std::string a = Submit("gate");
  ASSERT_TRUE(WaitForInFlight(1));
  const std::string b = Submit("record", 10, {a});
  const std::string c = Submit("record", 0);
  // The second worker skipped b (higher priority, not ready) and ran c.
  ASSERT_TRUE(WaitForState(c, JobState::kSucceeded));
  EXPECT_EQ(Job(b).state, JobState::kQueued);
  EXPECT_EQ(Order(), std::vector<std::string>{c});
  OpenGate();
  ASSERT_TRUE(WaitForState(b, JobState::kSucceeded));
  EXPECT_GE(Job(b).started_at_us, Job(a).finished_at_us);
  EXPECT_EQ(Order(), (std::vector<std::string>{c, b}));
}

TEST_F(SchedulerTest, FailedDependencyFailsTheDependentWithTheReason) {
  StartScheduler(1);
  const std::string a = Submit("gate");
  ASSERT_TRUE(WaitForInFlight(1));
  const std::string bad = Submit("broken_input", 5);
  const std::string b = Submit("record", 0, {bad});
  OpenGate();
  ASSERT_TRUE(WaitForState(b, JobState::kFailed));
  const JobRecord job = Job(b);
  ASSERT_TRUE(job.error.has_value());
  EXPECT_EQ(job.error->message, "dependency " + bad + " failed: scan.las: byte 812: bad header");
  EXPECT_TRUE(Order().empty());  // b's handler never ran
  EXPECT_EQ(Job(a).state, JobState::kSucceeded);
}

TEST_F(SchedulerTest, OneWorkerRunsByPriorityThenFifo) {
  const std::string low = Submit("record", 0);
  const std::string high1 = Submit("record", 10);
  const std::string mid = Submit("record", 5);
  const std::string high2 = Submit("record", 10);
  StartScheduler(1);
  ASSERT_TRUE(WaitFor([&] { return Order().size() == 4; }));
  EXPECT_EQ(Order(), (std::vector<std::string>{high1, high2, mid, low}));
}

TEST_F(SchedulerTest, TwoWorkersRunTwoJobsAtOnce) {
  StartScheduler(2);
  const std::string a = Submit("gate");
  const std::string b = Submit("gate");
  const std::string c = Submit("gate");
  ASSERT_TRUE(WaitForInFlight(2));
  auto counts = scheduler_->Counts();
  ASSERT_TRUE(counts.ok());
  EXPECT_EQ(counts->running, 2);
  EXPECT_EQ(counts->queued, 1);
  OpenGate();
  for (const auto& id : {a, b, c}) ASSERT_TRUE(WaitForState(id, JobState::kSucceeded));
  std::lock_guard lock(seen_.mutex);
  EXPECT_EQ(seen_.max_in_flight, 2);  // never more than concurrent_jobs
  counts = scheduler_->Counts();
  EXPECT_EQ(counts->running, 0);
  EXPECT_EQ(counts->queued, 0);
}

TEST_F(SchedulerTest, JobLeftRunningByADeadServerIsRerunOnStart) {
  const std::string id = Submit("write_report", 0, {}, "p");
  auto claimed = store_->ClaimNextJob("dead-server-1");  // the old server took it, then died
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  ASSERT_TRUE(store_->UpdateJobProgress(id, "halfway", 0.5).ok());
  // It had stored one of its two artifacts, and a dataset from it, when it died.
  auto blob = blobs_->PutBytes("half of a run");
  ASSERT_TRUE(blob.ok());
  storage::ArtifactRecord early;
  early.id = storage::NewId(storage::IdKind::kArtifact);
  early.job_id = id;
  early.name = "params.bin";
  early.media_type = "application/octet-stream";
  early.sha256 = blob->sha256;
  early.size = blob->size;
  ASSERT_TRUE(store_->AddArtifact(early).ok());
  storage::DatasetRecord registered;
  registered.id = storage::NewId(storage::IdKind::kDataset);
  registered.name = "from the first run";
  registered.files.push_back(storage::DatasetFile{"params.bin", blob->sha256, blob->size, "application/octet-stream"});
  registered.source_job_id = id;
  registered.source_artifact = "params.bin";
  ASSERT_TRUE(store_->InsertDataset(registered).ok());
  OpenStore();  // as after a restart
  ASSERT_EQ(Job(id).state, JobState::kRunning);
  StartScheduler(1);
  ASSERT_TRUE(WaitForState(id, JobState::kSucceeded));
  const JobRecord job = Job(id);
  EXPECT_EQ(job.attempts, 1);
  EXPECT_EQ(store_->GetDataset(registered.id).error().code, ErrorCode::kNotFound);
  const auto artifacts = store_->ListArtifacts(id);
  ASSERT_TRUE(artifacts.ok());
  for (const auto& a : *artifacts) EXPECT_NE(a.sha256, blob->sha256) << a.name;
  EXPECT_TRUE(HasMessage(id, "the server stopped while this job ran"));
  EXPECT_EQ(store_->ListArtifacts(id)->size(), 2u);
}

TEST_F(SchedulerTest, StopQueuesARunningJobAgainForTheNextStart) {
  StartScheduler(1);
  const std::string id = Submit("spin");
  ASSERT_TRUE(WaitFor([&] { return Job(id).stage == "spin"; }));
  scheduler_->Stop();
  EXPECT_FALSE(scheduler_->running());
  EXPECT_EQ(Job(id).state, JobState::kQueued);
  EXPECT_TRUE(HasMessage(id, "queued again"));
  // Higher priority than the re-queued spin job, so the one worker runs it first.
  const std::string done = Submit("record", 10);
  ASSERT_TRUE(scheduler_->Start().ok());
  scheduler_->Wake();
  ASSERT_TRUE(WaitForState(done, JobState::kSucceeded));
  ASSERT_TRUE(WaitFor([&] { return Job(id).state == JobState::kRunning; }));  // the spin job runs again
  ASSERT_TRUE(store_->CancelJob(id).ok());
  EXPECT_TRUE(WaitForState(id, JobState::kCancelled));
}

TEST_F(SchedulerTest, WakeRunsASubmittedJobWithoutWaitingForThePoll) {
  StartScheduler(1, std::chrono::hours(1));  // a missed Wake would wait an hour
  const std::string first = Submit("record");  // Submit() calls Wake()
  ASSERT_TRUE(WaitForState(first, JobState::kSucceeded));
  const std::string second = Submit("record");
  EXPECT_TRUE(WaitForState(second, JobState::kSucceeded));
}

TEST_F(SchedulerTest, RejectsAbsurdOptionsAndASecondStart) {
  auto check = [&](auto mutate, const std::string& field) {
    SchedulerOptions options;
    mutate(options);
    Scheduler scheduler(*store_, *blobs_, registry_, options);
    auto st = scheduler.Start();
    ASSERT_FALSE(st.ok()) << field;
    EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(st.error().message.rfind(field, 0), 0u) << st.error().message;
  };
  check([](SchedulerOptions& o) { o.concurrent_jobs = 0; }, "concurrent_jobs");
  check([](SchedulerOptions& o) { o.concurrent_jobs = 100000; }, "concurrent_jobs");
  check([](SchedulerOptions& o) { o.threads_per_job = -3; }, "threads_per_job");
  check([](SchedulerOptions& o) { o.poll_interval = 0ms; }, "poll_interval");
  check([](SchedulerOptions& o) { o.max_attempts = 0; }, "max_attempts");
  check([](SchedulerOptions& o) { o.worker_prefix.clear(); }, "worker_prefix");
  StartScheduler(1);
  auto again = scheduler_->Start();
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::kFailedPrecondition);
}

TEST_F(SchedulerTest, RegistryRejectsDuplicateAndMalformedTypes) {
  EXPECT_EQ(registry_.Register(std::make_unique<SpinHandler>()).error().code, ErrorCode::kAlreadyExists);
  EXPECT_EQ(registry_.Register(nullptr).error().code, ErrorCode::kInvalidArgument);
  class BadName : public JobHandler {
   public:
    std::string_view type() const override { return "../Bad Type"; }
    Status Run(JobContext&) override { return Status::Ok(); }
  };
  EXPECT_EQ(registry_.Register(std::make_unique<BadName>()).error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(registry_.Find("spin"), nullptr);
  EXPECT_EQ(registry_.Find("nope"), nullptr);
  EXPECT_EQ(registry_.Types().size(), 6u);
}

TEST_F(SchedulerTest, ArtifactWithABadNameOrTakenNameIsRefusedAndNotListed) {
  Submit("record");
  auto claimed = store_->ClaimNextJob("test-worker");
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  JobContext ctx(*store_, *blobs_, **claimed, 1, 0ms, nullptr);
  EXPECT_EQ(ctx.WriteArtifact("../etc/passwd", "text/plain", "x").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ctx.WriteArtifact("a.txt", "", "x").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ctx.WriteArtifact("a.txt", "text/plain bad", "x").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ctx.WriteArtifactFile("b.txt", "text/plain", tmp_.path() / "missing").error().code,
            ErrorCode::kNotFound);
  auto first = ctx.WriteArtifact("a.txt", "text/plain", "first");
  ASSERT_TRUE(first.ok()) << first.error().ToString();
  EXPECT_EQ(first->sha256, storage::Sha256Hex("first"));
  EXPECT_EQ(ctx.WriteArtifact("a.txt", "text/plain", "second").error().code, ErrorCode::kAlreadyExists);
  auto listed = store_->ListArtifacts((*claimed)->id);
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ((*listed)[0].size, 5u);
  // Progress with no throttle reaches the store; a cancel request turns it false.
  EXPECT_TRUE(ctx.progress().Update("stage", 0.25));
  EXPECT_DOUBLE_EQ(Job((*claimed)->id).fraction, 0.25);
  ASSERT_TRUE(store_->CancelJob((*claimed)->id).ok());
  EXPECT_FALSE(ctx.progress().Update("stage", 0.5));
  EXPECT_TRUE(ctx.cancel_requested());
}

}  // namespace
}  // namespace asbuilt::jobs
