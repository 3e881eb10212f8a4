// kill -9 in the middle of real work on real files: a child process uploads
// chunks, writes blobs and updates jobs, reporting each step to the parent
// only after the call returned (i.e. after it was acknowledged). The parent
// kills it at a random moment, reopens everything and checks that every
// acknowledged step survived, nothing partial is visible, and the work can
// continue. Several seeds move the kill point around.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "server/storage/blob_store.h"
#include "server/storage/data_directory.h"
#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"
#include "server/storage/upload_staging.h"
#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

constexpr size_t kUploadSize = 3 * 1024 * 1024 + 4321;

std::string UploadBytes(uint32_t seed) {
  std::string bytes(kUploadSize, '\0');
  std::mt19937 rng(seed);
  for (auto& c : bytes) c = static_cast<char>(rng());
  return bytes;
}

void Report(int fd, const std::string& line) {
  const std::string text = line + "\n";
  (void)!::write(fd, text.data(), text.size());  // < PIPE_BUF: one atomic write
}

[[noreturn]] void Fail(int fd, const std::string& what) {
  Report(fd, "E " + what);
  ::_exit(1);
}

// The child: real stores on the shared directory, step after step until killed.
[[noreturn]] void ChildWork(const std::filesystem::path& root, uint32_t seed, const std::string& upload_id,
                            const std::string& running_job, int out) {
  auto dir = DataDirectory::Open(root, {.min_free_bytes = 0});
  if (!dir.ok()) Fail(out, dir.error().ToString());
  BlobStore blobs(**dir);
  UploadStaging staging(**dir, blobs);
  SqliteMetadataStoreOptions options;
  options.blob_exists = [&](std::string_view sha) { return blobs.Exists(sha); };
  auto store = SqliteMetadataStore::Open((*dir)->database_path(), options);
  if (!store.ok()) Fail(out, store.error().ToString());
  const std::string data = UploadBytes(seed);
  if (auto st = staging.Begin(upload_id, data.size(), Sha256Hex(data)); !st.ok()) Fail(out, st.error().ToString());
  UploadRecord record;
  record.id = upload_id;
  record.dataset_name = "scan";
  record.file_name = "scan.las";
  record.expected_size = data.size();
  record.expected_sha256 = Sha256Hex(data);
  if (auto st = (*store)->InsertUpload(record); !st.ok()) Fail(out, st.error().ToString());
  JobRecord job;
  job.id = running_job;
  job.type = "reconstruct";
  if (auto st = (*store)->InsertJob(job); !st.ok()) Fail(out, st.error().ToString());
  auto claimed = (*store)->ClaimNextJob("child");
  if (!claimed.ok() || !*claimed) Fail(out, "claim failed");
  Report(out, "R " + running_job);

  std::mt19937 rng(seed * 7919u + 1);
  uint64_t offset = 0;
  for (int step = 0;; ++step) {
    if (offset < data.size()) {
      const size_t chunk = std::min<size_t>(data.size() - offset, 1 + rng() % (96 * 1024));
      auto next = staging.Append(upload_id, offset, std::string_view(data).substr(offset, chunk));
      if (!next.ok()) Fail(out, next.error().ToString());
      offset = *next;
      // The server mirrors the acknowledged offset into the upload's record.
      if (auto st = (*store)->UpdateUploadAcknowledged(upload_id, offset); !st.ok()) Fail(out, st.error().ToString());
      Report(out, "A " + std::to_string(offset));
    }
    if (step % 3 == 0) {
      auto writer = blobs.NewWriter();
      if (!writer.ok()) Fail(out, writer.error().ToString());
      std::string piece(1 + rng() % 50000, '\0');
      for (int k = 0; k < 6; ++k) {
        for (auto& c : piece) c = static_cast<char>(rng());
        if (auto st = (*writer)->Write(piece); !st.ok()) Fail(out, st.error().ToString());
      }
      auto blob = (*writer)->Commit();
      if (!blob.ok()) Fail(out, blob.error().ToString());
      Report(out, "B " + blob->sha256);
    }
    if (auto p = (*store)->UpdateJobProgress(running_job, "step " + std::to_string(step), 0.001 * step); !p.ok()) {
      Fail(out, p.error().ToString());
    }
    JobRecord queued;
    queued.id = NewId(IdKind::kJob);
    queued.type = "measure";
    queued.depends_on = {running_job};
    if (auto st = (*store)->InsertJob(queued); !st.ok()) Fail(out, st.error().ToString());
    Report(out, "J " + queued.id);
  }
}

struct ChildReport {
  uint64_t acknowledged = 0;
  std::vector<std::string> blobs;
  std::vector<std::string> jobs;
  bool claimed = false;
  std::vector<std::string> errors;
  size_t lines = 0;
};

void Parse(const std::string& line, ChildReport& report) {
  if (line.size() < 2) return;
  ++report.lines;
  const std::string value = line.substr(2);
  switch (line[0]) {
    case 'A': report.acknowledged = std::stoull(value); break;
    case 'B': report.blobs.push_back(value); break;
    case 'J': report.jobs.push_back(value); break;
    case 'R': report.claimed = true; break;
    default: report.errors.push_back(value); break;
  }
}

class StorageDurability : public ::testing::TestWithParam<uint32_t> {};

TEST_P(StorageDurability, AcknowledgedWorkSurvivesKillDashNine) {
  const uint32_t seed = GetParam();
  testing::TempDir tmp;
  const auto root = tmp.path() / "data";
  const std::string upload_id = NewId(IdKind::kUpload);
  const std::string running_job = NewId(IdKind::kJob);
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    ChildWork(root, seed, upload_id, running_job, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);

  // Let the child get through a seed-dependent number of steps, then kill it
  // at an arbitrary point inside whatever it is doing.
  std::mt19937 rng(seed);
  const size_t kill_after = 4 + rng() % 60;
  ChildReport report;
  std::string pending;
  char buffer[4096];
  while (report.lines < kill_after) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    pending.append(buffer, static_cast<size_t>(n));
    for (size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
      Parse(pending.substr(0, nl), report);
      pending.erase(0, nl + 1);
    }
  }
  ::usleep(rng() % 3000);
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  // Whatever the child reported before dying was acknowledged: read it all.
  while (true) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    pending.append(buffer, static_cast<size_t>(n));
  }
  ::close(pipe_fds[0]);
  for (size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
    Parse(pending.substr(0, nl), report);
    pending.erase(0, nl + 1);
  }
  ASSERT_TRUE(report.errors.empty()) << report.errors.front();
  ASSERT_TRUE(report.claimed) << "child died before it began";
  EXPECT_TRUE(WIFSIGNALED(status));

  // Reopen as the restarted server would: the dead child's lock is free.
  auto dir = DataDirectory::Open(root, {.min_free_bytes = 0});
  ASSERT_TRUE(dir.ok()) << dir.error().ToString();
  EXPECT_TRUE(std::filesystem::is_empty((*dir)->tmp_dir())) << "half-written temporaries must be cleaned";
  BlobStore blobs(**dir);
  UploadStaging staging(**dir, blobs);
  auto store = SqliteMetadataStore::Open((*dir)->database_path());
  ASSERT_TRUE(store.ok()) << store.error().ToString();
  EXPECT_TRUE((*store)->CheckIntegrity().ok());

  // Every blob reported is complete; nothing partial is listed.
  for (const auto& sha : report.blobs) EXPECT_TRUE(blobs.Verify(sha).ok()) << sha;
  auto listed = blobs.List();
  ASSERT_TRUE(listed.ok());
  EXPECT_GE(listed->size(), report.blobs.size());
  EXPECT_LE(listed->size(), report.blobs.size() + 1);  // at most one committed but not yet reported
  for (const auto& blob : *listed) EXPECT_TRUE(blobs.Verify(blob.sha256).ok()) << blob.sha256;

  // Every job reported exists; the running one is re-queued with a message.
  for (const auto& id : report.jobs) {
    auto job = (*store)->GetJob(id);
    ASSERT_TRUE(job.ok()) << id << ": " << job.error().ToString();
    EXPECT_EQ(job->state, JobState::kQueued);
  }
  auto requeued = (*store)->RequeueInterruptedJobs(5);
  ASSERT_TRUE(requeued.ok());
  EXPECT_EQ(*requeued, 1);
  auto interrupted = (*store)->GetJob(running_job);
  ASSERT_TRUE(interrupted.ok());
  EXPECT_EQ(interrupted->state, JobState::kQueued);
  EXPECT_EQ(interrupted->attempts, 1);
  EXPECT_FALSE((*store)->ListJobMessages(running_job, 0, 10)->empty());
  auto again = (*store)->ClaimNextJob("restarted");
  ASSERT_TRUE(again.ok() && *again);
  EXPECT_EQ((*again)->id, running_job);  // its dependents still wait for it

  // The upload kept at least every acknowledged byte, and they are the right
  // bytes; it resumes from where the staging file says and finishes.
  const std::string data = UploadBytes(seed);
  auto staged = staging.Get(upload_id);
  ASSERT_TRUE(staged.ok()) << staged.error().ToString();
  EXPECT_GE(staged->acknowledged, report.acknowledged);
  auto record = (*store)->GetUpload(upload_id);
  ASSERT_TRUE(record.ok()) << record.error().ToString();
  EXPECT_GE(record->acknowledged_bytes, report.acknowledged);  // mirrored before it was reported
  EXPECT_LE(record->acknowledged_bytes, staged->acknowledged);  // and only after the bytes were synced
  const std::string part = testing::ReadFile(((*dir)->uploads_dir() / (upload_id + ".part")).string());
  ASSERT_EQ(part.size(), staged->acknowledged);
  EXPECT_TRUE(part == data.substr(0, part.size())) << "staged bytes differ from what was sent";
  uint64_t offset = staged->acknowledged;
  while (offset < data.size()) {
    auto next = staging.Append(upload_id, offset, std::string_view(data).substr(offset, 256 * 1024));
    ASSERT_TRUE(next.ok()) << next.error().ToString();
    offset = *next;
  }
  auto finished = staging.Finish(upload_id);
  ASSERT_TRUE(finished.ok()) << finished.error().ToString();
  EXPECT_EQ(finished->sha256, Sha256Hex(data));
}

INSTANTIATE_TEST_SUITE_P(Seeds, StorageDurability, ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u));

}  // namespace
}  // namespace asbuilt::storage
