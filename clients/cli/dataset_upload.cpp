#include "clients/cli/dataset_upload.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "clients/cli/client_connection.h"
#include "clients/cli/enum_names.h"
#include "clients/cli/exit_codes.h"
#include "clients/cli/file_hash.h"
#include "clients/cli/local_files.h"
#include "clients/cli/retry_policy.h"

namespace asbuilt::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kUploadIdMetadata = "asbuilt-upload-id";

// Keeps the average rate of this run under max_rate_mbps.
class Throttle {
 public:
  explicit Throttle(double max_rate_mbps) : bytes_per_second_(max_rate_mbps * 1e6), start_(Clock::now()) {}
  void AfterSending(uint64_t bytes_this_run) const {
    if (bytes_per_second_ <= 0) return;
    const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(static_cast<double>(bytes_this_run) / bytes_per_second_));
    std::this_thread::sleep_until(due);
  }

 private:
  double bytes_per_second_;
  Clock::time_point start_;
};

// State shared by the attempts of one upload.
struct UploadRun {
  ClientConnection& connection;
  const ResumeStore& resume;
  const UploadOptions& options;
  v1::UploadHeader header;  // upload_id filled in once the server chose one
  ResumeRecord record;
  ProgressLine line;
  Clock::time_point started = Clock::now();
  uint64_t baseline = 0;  // the acknowledged offset when this run first sent
  bool baseline_known = false;
};

void RememberUploadId(UploadRun& run, const std::string& upload_id) {
  run.header.set_upload_id(upload_id);
  run.record.upload_id = upload_id;
  if (grpc::Status saved = run.resume.Save(run.record); !saved.ok()) {
    spdlog::warn("cannot keep the resume record ({}); an interrupted upload will start over", saved.error_message());
  }
}

// Where the server is with our upload: the acknowledged offset, or
// `complete` with the dataset. NOT_FOUND when it expired or never existed.
grpc::Status QueryUpload(ClientConnection& connection, const std::string& upload_id, v1::UploadStatus* status) {
  grpc::ClientContext context;
  connection.PrepareUnary(&context);
  v1::GetUploadStatusRequest request;
  request.set_upload_id(upload_id);
  return connection.datasets().GetUploadStatus(&context, request, status);
}

// One UploadDataset call: the header, then the file from `offset`.
grpc::Status StreamFrom(UploadRun& run, uint64_t offset, v1::UploadStatus* response) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(run.options.file.c_str(), "rb"), &std::fclose);
  if (!file) return ErrnoStatus("open", run.options.file, errno);
  if (std::fseek(file.get(), static_cast<long>(offset), SEEK_SET) != 0) return ErrnoStatus("seek", run.options.file, errno);

  grpc::ClientContext context;
  run.connection.PrepareStream(&context);
  std::unique_ptr<grpc::ClientWriter<v1::UploadDatasetRequest>> writer =
      run.connection.datasets().UploadDataset(&context, response);
  v1::UploadDatasetRequest request;
  *request.mutable_header() = run.header;
  if (!writer->Write(request)) return writer->Finish();
  if (run.header.upload_id().empty()) {
    // The server answers the header at once with the new upload's id (or
    // ends the call with an error, which Finish then reports).
    writer->WaitForInitialMetadata();
    const auto& metadata = context.GetServerInitialMetadata();
    auto found = metadata.find(kUploadIdMetadata);
    if (found == metadata.end()) return writer->Finish();
    RememberUploadId(run, std::string(found->second.data(), found->second.size()));
    spdlog::debug("upload id {}", run.header.upload_id());
  }

  const Throttle throttle(run.options.max_rate_mbps);
  const uint64_t total = run.header.total_size();
  std::vector<char> buffer(run.options.chunk_bytes);
  uint64_t at = offset;
  while (at < total) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buffer.size(), total - at));
    const size_t n = std::fread(buffer.data(), 1, want, file.get());
    if (n != want) {
      context.TryCancel();
      writer->Finish();
      return grpc::Status(grpc::StatusCode::ABORTED,
                          fmt::format("{}: changed while uploading (short read at byte {})", run.options.file.string(), at));
    }
    request.Clear();
    request.mutable_chunk()->set_offset(at);
    request.mutable_chunk()->set_data(buffer.data(), n);
    if (!writer->Write(request)) break;  // the server ended the call: Finish says why
    at += n;
    throttle.AfterSending(at - offset);
    const double elapsed = std::chrono::duration<double>(Clock::now() - run.started).count();
    run.line.Show(FormatTransferLine("upload", at, total, run.baseline, elapsed));
  }
  writer->WritesDone();
  return writer->Finish();
}

// The offset to continue from: 0 for a new upload, the server's
// acknowledged offset for a known one; `done` when it already completed.
grpc::Status ResumePoint(UploadRun& run, uint64_t* offset, bool* done, v1::UploadStatus* status) {
  *offset = 0;
  *done = false;
  if (run.header.upload_id().empty()) return grpc::Status::OK;
  grpc::Status queried = QueryUpload(run.connection, run.header.upload_id(), status);
  if (queried.error_code() == grpc::StatusCode::NOT_FOUND) {
    spdlog::info("upload {} is gone from the server (expired?); starting over", run.header.upload_id());
    run.header.clear_upload_id();
    run.resume.Remove(run.record.sha256);
    return grpc::Status::OK;
  }
  if (!queried.ok()) return queried;
  *done = status->complete();
  *offset = status->acknowledged_offset();
  return grpc::Status::OK;
}

grpc::Status UploadWithRetries(UploadRun& run, UploadOutcome* outcome) {
  const int max_retries = run.options.max_retries < 0 ? kMaxTransientRetries : run.options.max_retries;
  bool retried_mismatch = false;
  for (int attempt = 0;; ++attempt) {
    uint64_t offset = 0;
    bool done = false;
    v1::UploadStatus status;
    grpc::Status result = ResumePoint(run, &offset, &done, &status);
    if (result.ok() && !done) {
      if (!run.baseline_known) {
        run.baseline = offset;
        run.baseline_known = true;
        outcome->resumed_from = offset;
        if (offset > 0) {
          spdlog::info("resuming upload {} at {} of {}", run.header.upload_id(), FormatBytes(offset),
                       FormatBytes(run.header.total_size()));
        }
      }
      result = StreamFrom(run, offset, &status);
      done = result.ok() && status.complete();
      if (result.ok() && !done) {
        result = grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server ended the upload before it was complete");
      }
    }
    if (done) {
      outcome->dataset = status.dataset();
      outcome->upload_id = run.header.upload_id();
      run.resume.Remove(run.record.sha256);
      return grpc::Status::OK;
    }
    // A resume record whose upload the server refuses to continue (another
    // header, an offset it no longer has): start that upload over once.
    const bool mismatch = result.error_code() == grpc::StatusCode::FAILED_PRECONDITION &&
                          !run.header.upload_id().empty() && !retried_mismatch;
    if (mismatch) {
      spdlog::info("the server refused to resume upload {} ({}); starting over", run.header.upload_id(),
                   result.error_message());
      retried_mismatch = true;
      run.header.clear_upload_id();
      run.resume.Remove(run.record.sha256);
      continue;
    }
    if (!IsTransient(result) || attempt >= max_retries) {
      run.line.Clear();
      if (IsTransient(result) && !run.header.upload_id().empty()) {
        spdlog::info("run the same command again to resume upload {}", run.header.upload_id());
      }
      if (result.error_code() == grpc::StatusCode::INVALID_ARGUMENT) run.resume.Remove(run.record.sha256);
      return result;
    }
    const auto delay = BackoffDelay(attempt);
    run.line.Clear();
    spdlog::warn("{} ({}); retrying in {:.1f} s", StatusCodeName(result.error_code()), result.error_message(),
                 std::chrono::duration<double>(delay).count());
    std::this_thread::sleep_for(delay);
  }
}

}  // namespace

grpc::Status ParseDatasetKind(std::string_view name, v1::DatasetKind* kind) {
  const auto* value = FindEnumValue(*v1::DatasetKind_descriptor(), name);
  if (!value || value->number() == v1::DATASET_KIND_UNSPECIFIED) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        fmt::format("unknown dataset kind '{}'; valid kinds: {}", name,
                                    EnumNameList(*v1::DatasetKind_descriptor(), /*skip_unspecified=*/true)));
  }
  *kind = static_cast<v1::DatasetKind>(value->number());
  return grpc::Status::OK;
}

std::string DatasetKindName(v1::DatasetKind kind) { return ShortEnumName(*v1::DatasetKind_descriptor(), kind); }

grpc::Status UploadDatasetFile(ClientConnection& connection, const ResumeStore& resume, const UploadOptions& options,
                               UploadOutcome* outcome) {
  if (options.chunk_bytes == 0 || options.chunk_bytes > (4u << 20)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "chunk size must be 1 byte .. 4 MiB");
  }
  FileHash hash;
  if (grpc::Status status = HashFile(options.file, options.progress, &hash); !status.ok()) return status;
  if (hash.size == 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("{}: the file is empty", options.file.string()));
  }
  UploadRun run{connection, resume, options, {}, {}, ProgressLine(ProgressEnabled(options.progress))};
  run.header.set_name(options.name.empty() ? options.file.filename().string() : options.name);
  run.header.set_kind(options.kind);
  run.header.set_total_size(hash.size);
  run.header.set_sha256(hash.sha256);
  run.record = ResumeRecord{hash.sha256, "", connection.label(), hash.size, DatasetKindName(options.kind),
                            run.header.name(), std::filesystem::absolute(options.file).string()};

  // The same content, to the same server, as the same dataset: continue it.
  if (std::optional<ResumeRecord> previous = resume.Load(hash.sha256)) {
    if (previous->server == run.record.server && previous->size == hash.size && previous->kind == run.record.kind &&
        previous->name == run.record.name) {
      run.header.set_upload_id(previous->upload_id);
      run.record.upload_id = previous->upload_id;
    }
  }
  grpc::Status status = UploadWithRetries(run, outcome);
  if (status.ok()) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - run.started).count();
    run.line.Finish(FormatTransferLine("upload", hash.size, hash.size, run.baseline, elapsed));
  }
  return status;
}

}  // namespace asbuilt::cli
