// The job half of SqliteMetadataStore: queue, state machine, dependencies,
// progress and messages.
#include <algorithm>
#include <cmath>

#include "server/storage/page_token.h"
#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"
#include "server/storage/sqlite_records.h"
#include "server/storage/sqlite_store_util.h"

namespace asbuilt::storage {
namespace {

constexpr size_t kMaxJobTypeBytes = 64;
constexpr size_t kMaxParamsBytes = size_t{1} << 20;
constexpr size_t kMaxStageBytes = 128;
constexpr size_t kMaxWorkerBytes = 255;

Status ValidateJobType(std::string_view type) {
  if (type.empty() || type.size() > kMaxJobTypeBytes) {
    return MakeError(ErrorCode::kInvalidArgument, "job.type: must be 1.." + std::to_string(kMaxJobTypeBytes) + " bytes");
  }
  for (char c : type) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
      return MakeError(ErrorCode::kInvalidArgument, "job.type: only a-z, 0-9 and _ are allowed");
    }
  }
  return Status::Ok();
}

// Cuts text to at most `limit` bytes without splitting a UTF-8 sequence.
std::string_view CutUtf8(std::string_view text, size_t limit) {
  if (text.size() <= limit) return text;
  size_t end = limit;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end);
}

Error IllegalTransition(const JobRecord& job, JobState to) {
  return MakeError(ErrorCode::kFailedPrecondition, "job " + job.id + " is " + std::string(JobStateName(job.state)) +
                                                       "; it cannot become " + std::string(JobStateName(to)));
}

Result<JobRecord> MustLoadJob(SqliteConnection& c, std::string_view id) {
  auto job = LoadJob(c, id);
  if (!job.ok()) return job.error();
  if (!*job) return NotFoundError("job", id);
  return std::move(**job);
}

}  // namespace

Result<int64_t> SqliteMetadataStore::InsertMessage(SqliteConnection& c, std::string_view id, MessageLevel level,
                                                   std::string_view text) {
  auto next = c.Query("SELECT COALESCE(MAX(seq), 0) + 1 FROM job_messages WHERE job_id = ?");
  if (!next.ok()) return next.error();
  next->Bind(1, id);
  auto row = next->Step();
  if (!row.ok()) return row.error();
  const int64_t seq = next->Int(0);
  auto q = c.Query("INSERT INTO job_messages (job_id, seq, time, level, text) VALUES (?, ?, ?, ?, ?)");
  if (!q.ok()) return q.error();
  q->Bind(1, id).Bind(2, seq).Bind(3, Now()).Bind(4, MessageLevelName(level)).Bind(5, CutUtf8(text, kMaxMessageBytes));
  if (auto st = q->Run(); !st.ok()) return st.error();
  return seq;
}

Status SqliteMetadataStore::SetJobState(SqliteConnection& c, const JobRecord& job, JobState to,
                                        const std::optional<Error>& error, std::string_view worker) {
  if (!IsLegalTransition(job.state, to)) return IllegalTransition(job, to);
  const int64_t now = Now();
  JobRecord next = job;
  next.state = to;
  next.updated_at_us = now;
  switch (to) {
    case JobState::kRunning:
      next.started_at_us = now;
      next.worker = std::string(worker);
      next.stage.clear();
      next.fraction = 0.0;
      break;
    case JobState::kQueued:  // interrupted: it will run again from its inputs
      next.attempts += 1;
      next.worker.clear();
      next.stage.clear();
      next.fraction = 0.0;
      next.started_at_us = 0;
      break;
    case JobState::kSucceeded:
      next.fraction = 1.0;
      next.finished_at_us = now;
      break;
    case JobState::kFailed:
      next.finished_at_us = now;
      next.error = error ? error : Error{ErrorCode::kInternal, "failed without a reason"};
      break;
    case JobState::kCancelled:
      next.finished_at_us = now;
      next.error = error ? error : Error{ErrorCode::kCancelled, "cancelled"};
      break;
  }
  auto q = c.Query(
      "UPDATE jobs SET state = ?1, stage = ?2, fraction = ?3, attempts = ?4, worker = ?5, cancel_requested = ?6, "
      "error_code = ?7, error_message = ?8, started_at = ?9, finished_at = ?10, updated_at = ?11 "
      "WHERE id = ?12 AND state = ?13");
  if (!q.ok()) return q.error();
  q->Bind(1, JobStateName(to)).Bind(2, next.stage).BindDouble(3, next.fraction).Bind(4, int64_t{next.attempts});
  q->Bind(5, next.worker).Bind(6, int64_t{to == JobState::kQueued ? 0 : next.cancel_requested ? 1 : 0});
  if (next.error) q->Bind(7, ErrorCodeName(next.error->code)).Bind(8, next.error->message); else q->BindNull(7).BindNull(8);
  q->Bind(9, next.started_at_us).Bind(10, next.finished_at_us).Bind(11, now).Bind(12, job.id).Bind(13, JobStateName(job.state));
  if (auto st = q->Run(); !st.ok()) return st;
  if (c.Changes() != 1) return MakeError(ErrorCode::kInternal, "job " + job.id + " changed state under the write lock");
  return Status::Ok();
}

Status SqliteMetadataStore::FailJobsWithFailedDependencies(SqliteConnection& c) {
  // Each round fails one waiting job; its own dependents match in a later
  // round, so a failure cascades down a whole chain.
  while (true) {
    std::string job_id, dep_id, dep_state, dep_message;
    {
      auto q = c.Query(
          "SELECT j.id, p.id, p.state, COALESCE(p.error_message, '') FROM jobs j "
          "JOIN job_deps d ON d.job_id = j.id JOIN jobs p ON p.id = d.dep_id "
          "WHERE j.state = 'queued' AND p.state IN ('failed', 'cancelled') ORDER BY j.seq, d.position LIMIT 1");
      if (!q.ok()) return q.error();
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) return Status::Ok();
      job_id = q->Text(0);
      dep_id = q->Text(1);
      dep_state = q->Text(2);
      dep_message = q->Text(3);
    }
    auto job = MustLoadJob(c, job_id);
    if (!job.ok()) return job.error();
    const std::string reason = dep_state == "failed" ? "dependency " + dep_id + " failed: " + dep_message
                                                     : "dependency " + dep_id + " was cancelled";
    if (auto st = SetJobState(c, *job, JobState::kFailed, Error{ErrorCode::kFailedPrecondition, reason}); !st.ok()) {
      return st;
    }
    if (auto seq = InsertMessage(c, job_id, MessageLevel::kError, reason); !seq.ok()) return seq.error();
  }
}

Result<JobRecord> SqliteMetadataStore::InsertJob(JobRecord record) {
  if (auto st = ValidateId(record.id, IdKind::kJob, "job.id"); !st.ok()) return st.error();
  if (auto st = ValidateJobType(record.type); !st.ok()) return st.error();
  if (record.params.size() > kMaxParamsBytes) {
    return MakeError(ErrorCode::kInvalidArgument, "job.params: " + std::to_string(record.params.size()) +
                                                      " bytes, the limit is " + std::to_string(kMaxParamsBytes));
  }
  for (size_t i = 0; i < record.input_dataset_ids.size(); ++i) {
    const std::string field = "job.input_dataset_ids[" + std::to_string(i) + "]";
    if (auto st = ValidateId(record.input_dataset_ids[i], IdKind::kDataset, field); !st.ok()) return st.error();
  }
  for (size_t i = 0; i < record.depends_on.size(); ++i) {
    const std::string field = "job.depends_on[" + std::to_string(i) + "]";
    if (auto st = ValidateId(record.depends_on[i], IdKind::kJob, field); !st.ok()) return st.error();
  }
  const int64_t now = Now();
  std::optional<JobRecord> inserted;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto existing = LoadJob(c, record.id);
    if (!existing.ok()) return existing.error();
    if (*existing) return MakeError(ErrorCode::kAlreadyExists, "job " + record.id + " already exists");
    for (size_t i = 0; i < record.input_dataset_ids.size(); ++i) {
      auto q = c.Query("SELECT 1 FROM datasets WHERE id = ?");
      if (!q.ok()) return q.error();
      auto row = q->Bind(1, record.input_dataset_ids[i]).Step();
      if (!row.ok()) return row.error();
      if (!*row) {
        return MakeError(ErrorCode::kNotFound, "job.input_dataset_ids[" + std::to_string(i) + "]: dataset " +
                                                   record.input_dataset_ids[i] + " not found");
      }
    }
    for (size_t i = 0; i < record.depends_on.size(); ++i) {
      auto dep = LoadJob(c, record.depends_on[i]);
      if (!dep.ok()) return dep.error();
      if (!*dep) {
        return MakeError(ErrorCode::kNotFound,
                         "job.depends_on[" + std::to_string(i) + "]: job " + record.depends_on[i] + " not found");
      }
    }
    auto q = c.Query(
        "INSERT INTO jobs (id, type, params, priority, state, stage, fraction, attempts, owner, worker, "
        "cancel_requested, error_code, error_message, created_at, started_at, finished_at, updated_at) "
        "VALUES (?, ?, ?, ?, 'queued', '', 0, 0, ?, '', 0, NULL, NULL, ?, 0, 0, ?)");
    if (!q.ok()) return q.error();
    q->Bind(1, record.id).Bind(2, record.type).BindBlob(3, record.params).Bind(4, int64_t{record.priority});
    q->Bind(5, record.owner).Bind(6, now).Bind(7, now);
    if (auto run = q->Run(); !run.ok()) return run;
    for (size_t i = 0; i < record.input_dataset_ids.size(); ++i) {
      auto in = c.Query("INSERT INTO job_inputs (job_id, position, dataset_id) VALUES (?, ?, ?)");
      if (!in.ok()) return in.error();
      if (auto run = in->Bind(1, record.id).Bind(2, static_cast<int64_t>(i)).Bind(3, record.input_dataset_ids[i]).Run();
          !run.ok()) {
        return run;
      }
    }
    for (size_t i = 0; i < record.depends_on.size(); ++i) {
      auto dep = c.Query("INSERT INTO job_deps (job_id, position, dep_id) VALUES (?, ?, ?)");
      if (!dep.ok()) return dep.error();
      if (auto run = dep->Bind(1, record.id).Bind(2, static_cast<int64_t>(i)).Bind(3, record.depends_on[i]).Run();
          !run.ok()) {
        return run;
      }
    }
    // A dependency that already failed fails the new job at once.
    if (auto failed = FailJobsWithFailedDependencies(c); !failed.ok()) return failed;
    auto loaded = MustLoadJob(c, record.id);
    if (!loaded.ok()) return loaded.error();
    inserted = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return std::move(*inserted);
}

Result<JobRecord> SqliteMetadataStore::GetJob(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  std::optional<JobRecord> found;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto loaded = MustLoadJob(c, id);
    if (!loaded.ok()) return loaded.error();
    found = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return std::move(*found);
}

Result<int> SqliteMetadataStore::DeleteJobOutputs(std::string_view job_id) {
  if (auto st = ValidateId(job_id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  int deleted = 0;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto job = LoadJob(c, job_id);
    if (!job.ok()) return job.error();
    if (!*job) return NotFoundError("job", job_id);
    if ((*job)->state != JobState::kRunning) {
      return MakeError(ErrorCode::kFailedPrecondition, "job " + std::string(job_id) + " is " +
                                                           std::string(JobStateName((*job)->state)) +
                                                           "; only a running job's earlier outputs are cleared");
    }
    auto artifacts = c.Query("DELETE FROM artifacts WHERE job_id = ?");
    if (!artifacts.ok()) return artifacts.error();
    if (auto run = artifacts->Bind(1, job_id).Run(); !run.ok()) return run;
    deleted += c.Changes();
    auto datasets = c.Query(
        "DELETE FROM datasets WHERE source_job_id = ?1 AND id NOT IN (SELECT i.dataset_id FROM job_inputs i "
        "JOIN jobs j ON j.id = i.job_id WHERE j.state IN ('queued', 'running'))");
    if (!datasets.ok()) return datasets.error();
    if (auto run = datasets->Bind(1, job_id).Run(); !run.ok()) return run;
    deleted += c.Changes();
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return deleted;
}

Result<std::vector<JobCount>> SqliteMetadataStore::CountJobs() {
  std::vector<JobCount> counts;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT type, state, COUNT(*) FROM jobs GROUP BY type, state ORDER BY type, state");
    if (!q.ok()) return q.error();
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) return Status::Ok();
      const auto state = ParseJobState(q->Text(1));
      if (!state) return MakeError(ErrorCode::kInvalidData, "jobs: unknown state " + q->Text(1));
      counts.push_back(JobCount{q->Text(0), *state, q->Int(2)});
    }
  });
  if (!st.ok()) return st.error();
  return counts;
}

Result<ListPage<JobRecord>> SqliteMetadataStore::ListJobs(const JobFilter& filter, const PageRequest& page) {
  if (auto st = ValidatePageSize(page.page_size); !st.ok()) return st.error();
  std::optional<int64_t> before;
  if (!page.page_token.empty()) {
    auto decoded = DecodeSeqToken(page.page_token);
    if (!decoded.ok()) return decoded.error();
    before = *decoded;
  }
  ListPage<JobRecord> result;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    // Newest first by insertion sequence: stable under concurrent inserts.
    auto q = c.Query(
        "SELECT seq, id FROM jobs WHERE (?1 IS NULL OR state = ?1) AND (?2 = '' OR type = ?2) "
        "AND (?3 IS NULL OR owner = ?3) AND (?4 IS NULL OR seq < ?4) ORDER BY seq DESC LIMIT ?5");
    if (!q.ok()) return q.error();
    if (filter.state) q->Bind(1, JobStateName(*filter.state)); else q->BindNull(1);
    q->Bind(2, filter.type);
    if (filter.owner) q->Bind(3, *filter.owner); else q->BindNull(3);
    if (before) q->Bind(4, *before); else q->BindNull(4);
    q->Bind(5, int64_t{page.page_size} + 1);
    std::vector<std::pair<int64_t, std::string>> rows;
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) break;
      rows.emplace_back(q->Int(0), q->Text(1));
    }
    const bool more = rows.size() > static_cast<size_t>(page.page_size);
    if (more) rows.pop_back();
    for (const auto& [seq, id] : rows) {
      auto loaded = MustLoadJob(c, id);
      if (!loaded.ok()) return loaded.error();
      result.items.push_back(std::move(loaded.value()));
    }
    if (more) result.next_page_token = EncodeSeqToken(rows.back().first);
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return result;
}

Result<bool> SqliteMetadataStore::UpdateJobProgress(std::string_view id, std::string_view stage, double fraction) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  if (!std::isfinite(fraction)) return MakeError(ErrorCode::kInvalidArgument, "fraction: not a finite number");
  fraction = std::clamp(fraction, 0.0, 1.0);
  const std::string_view cut_stage = CutUtf8(stage, kMaxStageBytes);
  const int64_t now = Now();
  bool cancel_requested = false;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    {
      auto q = c.Query(
          "UPDATE jobs SET stage = ?, fraction = ?, updated_at = ? WHERE id = ? AND state = 'running' "
          "RETURNING cancel_requested");
      if (!q.ok()) return q.error();
      auto row = q->Bind(1, cut_stage).BindDouble(2, fraction).Bind(3, now).Bind(4, id).Step();
      if (!row.ok()) return row.error();
      if (*row) {
        cancel_requested = q->Int(0) != 0;
        auto done = q->Step();  // finish the statement so the change is complete
        return done.ok() ? Status::Ok() : Status(done.error());
      }
    }
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    return MakeError(ErrorCode::kFailedPrecondition,
                     "job " + std::string(id) + " is " + std::string(JobStateName(job->state)) + ", not running");
  });
  if (!st.ok()) return st.error();
  return cancel_requested;
}

Result<JobRecord> SqliteMetadataStore::TransitionJob(std::string_view id, JobState to, std::optional<Error> error) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  if (to == JobState::kFailed && !error) {
    return MakeError(ErrorCode::kInvalidArgument, "error: a failed job needs a code and reason");
  }
  std::optional<JobRecord> updated;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    if (auto set = SetJobState(c, *job, to, error); !set.ok()) return set;
    if (to == JobState::kFailed || to == JobState::kCancelled) {
      if (auto failed = FailJobsWithFailedDependencies(c); !failed.ok()) return failed;
    }
    auto loaded = MustLoadJob(c, id);
    if (!loaded.ok()) return loaded.error();
    updated = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return std::move(*updated);
}

Result<JobRecord> SqliteMetadataStore::CancelJob(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  std::optional<JobRecord> updated;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    if (job->state == JobState::kQueued) {
      if (auto set = SetJobState(c, *job, JobState::kCancelled, Error{ErrorCode::kCancelled, "cancelled by request"});
          !set.ok()) {
        return set;
      }
      if (auto failed = FailJobsWithFailedDependencies(c); !failed.ok()) return failed;
    } else if (job->state == JobState::kRunning) {
      auto q = c.Query("UPDATE jobs SET cancel_requested = 1, updated_at = ? WHERE id = ?");
      if (!q.ok()) return q.error();
      if (auto run = q->Bind(1, Now()).Bind(2, id).Run(); !run.ok()) return run;
      if (auto seq = InsertMessage(c, id, MessageLevel::kInfo, "cancellation requested"); !seq.ok()) return seq.error();
    } else {
      return MakeError(ErrorCode::kFailedPrecondition,
                       "job " + std::string(id) + " already " + std::string(JobStateName(job->state)));
    }
    auto loaded = MustLoadJob(c, id);
    if (!loaded.ok()) return loaded.error();
    updated = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return std::move(*updated);
}

Result<int64_t> SqliteMetadataStore::AppendJobMessage(std::string_view id, MessageLevel level, std::string_view text) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  int64_t seq = 0;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    auto inserted = InsertMessage(c, id, level, text);
    if (!inserted.ok()) return inserted.error();
    seq = *inserted;
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return seq;
}

Result<std::vector<JobMessageRecord>> SqliteMetadataStore::ListJobMessages(std::string_view id, int64_t after_seq,
                                                                           int limit) {
  if (auto st = ValidateId(id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  if (auto st = ValidatePageSize(limit); !st.ok()) return st.error();
  std::vector<JobMessageRecord> messages;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    auto q = c.Query("SELECT seq, time, level, text FROM job_messages WHERE job_id = ? AND seq > ? ORDER BY seq LIMIT ?");
    if (!q.ok()) return q.error();
    q->Bind(1, id).Bind(2, after_seq).Bind(3, int64_t{limit});
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) break;
      const std::string level = q->Text(2);
      messages.push_back(JobMessageRecord{std::string(id), q->Int(0), q->Int(1),
                                          level == "error"     ? MessageLevel::kError
                                          : level == "warning" ? MessageLevel::kWarning
                                                               : MessageLevel::kInfo,
                                          q->Text(3)});
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return messages;
}

Result<std::optional<JobRecord>> SqliteMetadataStore::ClaimNextJob(std::string_view worker) {
  if (worker.empty() || worker.size() > kMaxWorkerBytes) {
    return MakeError(ErrorCode::kInvalidArgument, "worker: must be 1.." + std::to_string(kMaxWorkerBytes) + " bytes");
  }
  std::optional<JobRecord> claimed;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    if (auto failed = FailJobsWithFailedDependencies(c); !failed.ok()) return failed;
    std::string id;
    {
      auto q = c.Query(
          "SELECT id FROM jobs j WHERE state = 'queued' AND NOT EXISTS ("
          "SELECT 1 FROM job_deps d JOIN jobs p ON p.id = d.dep_id WHERE d.job_id = j.id AND p.state != 'succeeded') "
          "ORDER BY priority DESC, seq ASC LIMIT 1");
      if (!q.ok()) return q.error();
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) return Status::Ok();
      id = q->Text(0);
    }
    auto job = MustLoadJob(c, id);
    if (!job.ok()) return job.error();
    if (auto set = SetJobState(c, *job, JobState::kRunning, std::nullopt, worker); !set.ok()) return set;
    auto loaded = MustLoadJob(c, id);
    if (!loaded.ok()) return loaded.error();
    claimed = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return claimed;
}

Result<int> SqliteMetadataStore::RequeueInterruptedJobs(int max_attempts) {
  if (max_attempts < 1) return MakeError(ErrorCode::kInvalidArgument, "max_attempts: must be at least 1");
  int requeued = 0;
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    std::vector<std::string> ids;
    {
      auto q = c.Query("SELECT id FROM jobs WHERE state = 'running' ORDER BY seq");
      if (!q.ok()) return q.error();
      auto id_column = q->TextColumn();
      if (!id_column.ok()) return id_column.error();
      ids = std::move(*id_column);
    }
    for (const auto& id : ids) {
      auto job = MustLoadJob(c, id);
      if (!job.ok()) return job.error();
      const int interruptions = job->attempts + 1;
      std::string text;
      if (interruptions >= max_attempts) {
        text = "the server stopped while this job ran, " + std::to_string(interruptions) +
               " times; it is not retried again";
        if (auto set = SetJobState(c, *job, JobState::kFailed, Error{ErrorCode::kInternal, text}); !set.ok()) return set;
      } else {
        text = "the server stopped while this job ran (worker " + job->worker + ", stage '" + job->stage +
               "'); queued again to re-run from its inputs (interruption " + std::to_string(interruptions) + ")";
        if (auto set = SetJobState(c, *job, JobState::kQueued, std::nullopt); !set.ok()) return set;
        ++requeued;
      }
      if (auto seq = InsertMessage(c, id, MessageLevel::kWarning, text); !seq.ok()) return seq.error();
    }
    return FailJobsWithFailedDependencies(c);
  });
  if (!st.ok()) return st.error();
  return requeued;
}

}  // namespace asbuilt::storage
