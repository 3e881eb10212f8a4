#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

// Designated initializers that omit fields trip GCC 12's
// -Wmissing-field-initializers, so tests build requests with these.
PageRequest Page(int size, std::string token = "") {
  PageRequest page;
  page.page_size = size;
  page.page_token = std::move(token);
  return page;
}

class SqliteJobsTest : public ::testing::Test {
 protected:
  void SetUp() override { Open(); }
  void Open() {
    store_.reset();
    auto store = SqliteMetadataStore::Open(tmp_.path() / "metadata.sqlite3");
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(store.value());
  }
  std::string Submit(int priority = 0, std::vector<std::string> deps = {}, std::string type = "measure") {
    JobRecord job;
    job.id = NewId(IdKind::kJob);
    job.type = std::move(type);
    job.priority = priority;
    job.params = std::string("\x0a\x03" "abc\x00", 6);
    job.depends_on = std::move(deps);
    auto inserted = store_->InsertJob(job);
    EXPECT_TRUE(inserted.ok()) << inserted.error().ToString();
    return job.id;
  }
  std::string ClaimId(const std::string& worker = "w1") {
    auto claimed = store_->ClaimNextJob(worker);
    EXPECT_TRUE(claimed.ok()) << claimed.error().ToString();
    return (claimed.ok() && *claimed) ? (*claimed)->id : "";
  }
  JobState State(const std::string& id) { return store_->GetJob(id)->state; }

  testing::TempDir tmp_;
  std::unique_ptr<SqliteMetadataStore> store_;
};

TEST_F(SqliteJobsTest, InsertedJobRoundTrips) {
  auto d = DatasetRecord{NewId(IdKind::kDataset), "cloud", DatasetKind::kPointCloud, "", 0, {}, "", "", ""};
  ASSERT_TRUE(store_->InsertDataset(d).ok());
  JobRecord job;
  job.id = NewId(IdKind::kJob);
  job.type = "segment";
  job.params = std::string("\x00\x01\x02", 3);
  job.input_dataset_ids = {d.id};
  job.priority = 5;
  job.owner = "tok_x";
  ASSERT_TRUE(store_->InsertJob(job).ok());
  Open();
  auto got = store_->GetJob(job.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->type, "segment");
  EXPECT_EQ(got->params, job.params);
  EXPECT_EQ(got->input_dataset_ids, job.input_dataset_ids);
  EXPECT_EQ(got->priority, 5);
  EXPECT_EQ(got->state, JobState::kQueued);
  EXPECT_EQ(got->attempts, 0);
  EXPECT_FALSE(got->error.has_value());
  EXPECT_GT(got->created_at_us, 0);
}

TEST_F(SqliteJobsTest, InsertValidatesTypeInputsAndDependencies) {
  JobRecord job;
  job.id = NewId(IdKind::kJob);
  job.type = "Bad Type";
  EXPECT_EQ(store_->InsertJob(job).error().code, ErrorCode::kInvalidArgument);
  job.type = "measure";
  job.input_dataset_ids = {NewId(IdKind::kDataset)};
  auto missing = store_->InsertJob(job);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(missing.error().message.rfind("job.input_dataset_ids[0]", 0), 0u) << missing.error().message;
  job.input_dataset_ids = {};
  job.depends_on = {NewId(IdKind::kJob)};
  EXPECT_EQ(store_->InsertJob(job).error().code, ErrorCode::kNotFound);
  job.depends_on = {"job_../../x"};
  EXPECT_EQ(store_->InsertJob(job).error().code, ErrorCode::kInvalidArgument);
  job.depends_on = {};
  job.params.assign((size_t{1} << 20) + 1, 'p');
  EXPECT_EQ(store_->InsertJob(job).error().code, ErrorCode::kInvalidArgument);
  job.params.clear();
  ASSERT_TRUE(store_->InsertJob(job).ok());
  EXPECT_EQ(store_->InsertJob(job).error().code, ErrorCode::kAlreadyExists);
  EXPECT_TRUE(store_->CheckIntegrity().ok());  // failed inserts rolled back completely
}

TEST_F(SqliteJobsTest, StateMachineAllowsOnlyLegalTransitions) {
  const std::string id = Submit();
  auto bad = store_->TransitionJob(id, JobState::kSucceeded);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(bad.error().message.find("is queued; it cannot become succeeded"), std::string::npos);
  ASSERT_EQ(ClaimId("worker-a"), id);
  auto running = store_->GetJob(id);
  EXPECT_EQ(running->state, JobState::kRunning);
  EXPECT_EQ(running->worker, "worker-a");
  EXPECT_GT(running->started_at_us, 0);
  auto done = store_->TransitionJob(id, JobState::kSucceeded);
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(done->fraction, 1.0);
  EXPECT_GT(done->finished_at_us, 0);
  for (JobState to : {JobState::kQueued, JobState::kRunning, JobState::kFailed, JobState::kCancelled}) {
    EXPECT_EQ(store_->TransitionJob(id, to, Error{ErrorCode::kInternal, "x"}).error().code,
              ErrorCode::kFailedPrecondition);
  }
  const std::string failing = Submit();
  ASSERT_EQ(ClaimId(), failing);
  EXPECT_EQ(store_->TransitionJob(failing, JobState::kFailed).error().code, ErrorCode::kInvalidArgument);
  auto failed = store_->TransitionJob(failing, JobState::kFailed, Error{ErrorCode::kDegenerate, "all points on one plane"});
  ASSERT_TRUE(failed.ok());
  ASSERT_TRUE(failed->error.has_value());
  EXPECT_EQ(failed->error->code, ErrorCode::kDegenerate);
  EXPECT_EQ(failed->error->message, "all points on one plane");
  EXPECT_EQ(store_->TransitionJob(NewId(IdKind::kJob), JobState::kRunning).error().code, ErrorCode::kNotFound);
}

TEST_F(SqliteJobsTest, ProgressIsRecordedOnlyWhileRunningAndReportsCancellation) {
  const std::string id = Submit();
  EXPECT_EQ(store_->UpdateJobProgress(id, "normals", 0.5).error().code, ErrorCode::kFailedPrecondition);
  ASSERT_EQ(ClaimId(), id);
  auto cancel = store_->UpdateJobProgress(id, "normals", 0.25);
  ASSERT_TRUE(cancel.ok());
  EXPECT_FALSE(*cancel);
  auto job = store_->GetJob(id);
  EXPECT_EQ(job->stage, "normals");
  EXPECT_DOUBLE_EQ(job->fraction, 0.25);
  EXPECT_TRUE(store_->UpdateJobProgress(id, "fit", 7.0).ok());  // clamped
  EXPECT_DOUBLE_EQ(store_->GetJob(id)->fraction, 1.0);
  EXPECT_EQ(store_->UpdateJobProgress(id, "fit", std::nan("")).error().code, ErrorCode::kInvalidArgument);
  auto requested = store_->CancelJob(id);
  ASSERT_TRUE(requested.ok());
  EXPECT_EQ(requested->state, JobState::kRunning);
  EXPECT_TRUE(requested->cancel_requested);
  EXPECT_TRUE(*store_->UpdateJobProgress(id, "fit", 0.5));
  ASSERT_TRUE(store_->TransitionJob(id, JobState::kCancelled).ok());
  EXPECT_EQ(store_->CancelJob(id).error().code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(store_->UpdateJobProgress(NewId(IdKind::kJob), "x", 0).error().code, ErrorCode::kNotFound);
}

TEST_F(SqliteJobsTest, ClaimTakesHighestPriorityThenOldest) {
  const std::string low1 = Submit(0);
  const std::string high1 = Submit(10);
  const std::string low2 = Submit(0);
  const std::string high2 = Submit(10);
  const std::string urgent = Submit(99);
  EXPECT_EQ(ClaimId(), urgent);
  EXPECT_EQ(ClaimId(), high1);
  EXPECT_EQ(ClaimId(), high2);
  EXPECT_EQ(ClaimId(), low1);
  EXPECT_EQ(ClaimId(), low2);
  EXPECT_EQ(ClaimId(), "");
  EXPECT_EQ(store_->ClaimNextJob("").error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteJobsTest, CountJobsGroupsByTypeAndState) {
  EXPECT_TRUE(store_->CountJobs()->empty());
  Submit(0, {}, "measure");
  Submit(0, {}, "measure");
  Submit(0, {}, "preprocess");
  const std::string running = ClaimId();
  auto counts = store_->CountJobs();
  ASSERT_TRUE(counts.ok()) << counts.error().ToString();
  int64_t total = 0;
  int64_t running_count = 0;
  for (const auto& c : *counts) {
    total += c.count;
    if (c.state == JobState::kRunning) {
      running_count += c.count;
      EXPECT_EQ(c.type, store_->GetJob(running)->type);
    }
  }
  EXPECT_EQ(total, 3);
  EXPECT_EQ(running_count, 1);
  EXPECT_EQ(counts->size(), 3u);  // measure running (the oldest), measure queued, preprocess queued
}

TEST_F(SqliteJobsTest, DeleteJobOutputsOnlyForARunningJob) {
  const std::string id = Submit();
  EXPECT_EQ(store_->DeleteJobOutputs(id).error().code, ErrorCode::kFailedPrecondition);  // queued
  ASSERT_EQ(ClaimId(), id);
  auto none = store_->DeleteJobOutputs(id);
  ASSERT_TRUE(none.ok()) << none.error().ToString();
  EXPECT_EQ(*none, 0);
  EXPECT_EQ(store_->DeleteJobOutputs("job_00000000000000000000000000000000").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->DeleteJobOutputs("../x").error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteJobsTest, DependentJobWaitsForItsDependencyToSucceed) {
  const std::string reconstruct = Submit(0, {}, "reconstruct");
  const std::string measure = Submit(50, {reconstruct}, "measure");
  EXPECT_EQ(ClaimId(), reconstruct);  // measure has higher priority but must wait
  EXPECT_EQ(ClaimId(), "");
  ASSERT_TRUE(store_->TransitionJob(reconstruct, JobState::kSucceeded).ok());
  EXPECT_EQ(ClaimId(), measure);
}

TEST_F(SqliteJobsTest, FailedDependencyFailsTheWholeChainWithTheReason) {
  const std::string a = Submit();
  const std::string b = Submit(0, {a});
  const std::string c = Submit(0, {b});
  const std::string independent = Submit();
  ASSERT_EQ(ClaimId(), a);
  ASSERT_TRUE(store_->TransitionJob(a, JobState::kFailed, Error{ErrorCode::kInvalidData, "scan.las: byte 812: bad header"}).ok());
  auto job_b = store_->GetJob(b);
  ASSERT_EQ(job_b->state, JobState::kFailed);
  ASSERT_TRUE(job_b->error.has_value());
  EXPECT_EQ(job_b->error->code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(job_b->error->message, "dependency " + a + " failed: scan.las: byte 812: bad header");
  auto job_c = store_->GetJob(c);
  ASSERT_EQ(job_c->state, JobState::kFailed);
  EXPECT_EQ(job_c->error->message.rfind("dependency " + b + " failed: dependency " + a, 0), 0u) << job_c->error->message;
  auto messages = store_->ListJobMessages(b, 0, 10);
  ASSERT_TRUE(messages.ok());
  ASSERT_EQ(messages->size(), 1u);
  EXPECT_EQ((*messages)[0].level, MessageLevel::kError);
  EXPECT_EQ(State(independent), JobState::kQueued);
  EXPECT_EQ(ClaimId(), independent);

  // A job submitted on an already-failed dependency fails at once; one on a
  // cancelled dependency says so.
  const std::string late = Submit(0, {a});
  EXPECT_EQ(State(late), JobState::kFailed);
  const std::string d = Submit();
  const std::string e = Submit(0, {d});
  ASSERT_TRUE(store_->CancelJob(d).ok());
  EXPECT_EQ(store_->GetJob(e)->error->message, "dependency " + d + " was cancelled");
}

TEST_F(SqliteJobsTest, MessagesAreNumberedPerJobAndPaged) {
  const std::string id = Submit();
  for (int i = 1; i <= 5; ++i) {
    auto seq = store_->AppendJobMessage(id, i == 5 ? MessageLevel::kWarning : MessageLevel::kInfo,
                                        "step " + std::to_string(i));
    ASSERT_TRUE(seq.ok());
    EXPECT_EQ(*seq, i);
  }
  auto after2 = store_->ListJobMessages(id, 2, 2);
  ASSERT_TRUE(after2.ok());
  ASSERT_EQ(after2->size(), 2u);
  EXPECT_EQ((*after2)[0].seq, 3);
  EXPECT_EQ((*after2)[0].text, "step 3");
  EXPECT_EQ(store_->ListJobMessages(id, 4, 100)->at(0).level, MessageLevel::kWarning);
  // Overlong text is cut at a character boundary, not mid-sequence.
  std::string long_text(kMaxMessageBytes - 1, 'x');
  long_text += "ü tail";
  ASSERT_TRUE(store_->AppendJobMessage(id, MessageLevel::kInfo, long_text).ok());
  const std::string stored = store_->ListJobMessages(id, 5, 1)->at(0).text;
  EXPECT_EQ(stored, std::string(kMaxMessageBytes - 1, 'x'));
  EXPECT_EQ(store_->AppendJobMessage(NewId(IdKind::kJob), MessageLevel::kInfo, "x").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(store_->ListJobMessages(id, 0, 0).error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteJobsTest, InterruptedJobsAreRequeuedWithAMessageAndGiveUpAfterMaxAttempts) {
  const std::string id = Submit();
  const std::string queued = Submit();
  ASSERT_EQ(ClaimId("w-dead"), id);
  ASSERT_TRUE(store_->UpdateJobProgress(id, "fit", 0.7).ok());
  Open();  // the "server" restarts
  auto requeued = store_->RequeueInterruptedJobs(3);
  ASSERT_TRUE(requeued.ok());
  EXPECT_EQ(*requeued, 1);
  auto job = store_->GetJob(id);
  EXPECT_EQ(job->state, JobState::kQueued);
  EXPECT_EQ(job->attempts, 1);
  EXPECT_EQ(job->worker, "");
  EXPECT_EQ(job->fraction, 0.0);
  auto messages = store_->ListJobMessages(id, 0, 10);
  ASSERT_EQ(messages->size(), 1u);
  EXPECT_NE((*messages)[0].text.find("w-dead"), std::string::npos);
  EXPECT_EQ(ClaimId(), id);  // keeps its place at the front of the queue
  EXPECT_EQ(*store_->RequeueInterruptedJobs(3), 1);
  EXPECT_EQ(ClaimId(), id);
  EXPECT_EQ(*store_->RequeueInterruptedJobs(3), 0);  // third interruption: give up
  auto gave_up = store_->GetJob(id);
  EXPECT_EQ(gave_up->state, JobState::kFailed);
  EXPECT_NE(gave_up->error->message.find("3 times"), std::string::npos);
  EXPECT_EQ(State(queued), JobState::kQueued);
  EXPECT_EQ(store_->RequeueInterruptedJobs(0).error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteJobsTest, ListJobsFiltersAndPages) {
  std::vector<std::string> ids;
  for (int i = 0; i < 12; ++i) ids.push_back(Submit(0, {}, i % 2 ? "measure" : "segment"));
  ASSERT_EQ(ClaimId(), ids[0]);
  JobFilter running_filter;
  running_filter.state = JobState::kRunning;
  auto running = store_->ListJobs(running_filter, Page(50));
  ASSERT_EQ(running->items.size(), 1u);
  EXPECT_EQ(running->items[0].id, ids[0]);
  JobFilter measure_filter;
  measure_filter.type = "measure";
  auto measure = store_->ListJobs(measure_filter, Page(50));
  EXPECT_EQ(measure->items.size(), 6u);
  std::vector<std::string> seen;
  PageRequest page = Page(5);
  do {
    auto result = store_->ListJobs({}, page);
    ASSERT_TRUE(result.ok());
    for (const auto& j : result->items) seen.push_back(j.id);
    Submit();  // inserted while paging: newer, never shifts the rest
    page.page_token = result->next_page_token;
  } while (!page.page_token.empty());
  EXPECT_EQ(seen, std::vector<std::string>(ids.rbegin(), ids.rend()));
  EXPECT_EQ(store_->ListJobs({}, Page(5, "t1.1.x")).error().code, ErrorCode::kInvalidArgument);
}

TEST_F(SqliteJobsTest, FourThreadsClaimTwoHundredJobsEachExactlyOnceInOrder) {
  // Priorities 0..3 interleaved; the expected global order is priority desc, FIFO.
  std::vector<std::pair<int, std::string>> submitted;
  for (int i = 0; i < 200; ++i) {
    const int priority = (i * 7) % 4;
    submitted.emplace_back(priority, Submit(priority));
  }
  std::map<std::string, size_t> rank;
  {
    std::vector<size_t> order(submitted.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return submitted[a].first > submitted[b].first; });
    for (size_t r = 0; r < order.size(); ++r) rank[submitted[order[r]].second] = r;
  }
  std::vector<std::vector<std::string>> claimed_by(4);
  std::vector<std::thread> threads;
  std::atomic<int> errors{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      while (true) {
        auto claimed = store_->ClaimNextJob("worker-" + std::to_string(t));
        if (!claimed.ok()) { ++errors; return; }
        if (!*claimed) return;
        claimed_by[t].push_back((*claimed)->id);
        // Reads and progress from other threads run meanwhile.
        if (!store_->UpdateJobProgress((*claimed)->id, "work", 0.5).ok()) ++errors;
        if (!store_->GetJob((*claimed)->id).ok()) ++errors;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  std::map<std::string, int> count;
  for (int t = 0; t < 4; ++t) {
    for (const auto& id : claimed_by[t]) ++count[id];
    // Claims are serialized, so each thread's claims follow the global order.
    for (size_t i = 1; i < claimed_by[t].size(); ++i) {
      EXPECT_LT(rank[claimed_by[t][i - 1]], rank[claimed_by[t][i]]) << "thread " << t;
    }
  }
  EXPECT_EQ(count.size(), 200u);
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << id;
  for (const auto& [priority, id] : submitted) EXPECT_EQ(State(id), JobState::kRunning);
}

}  // namespace
}  // namespace asbuilt::storage
