#include "clients/cli/run/in_process_run.h"

#include <unistd.h>

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "clients/cli/client_connection.h"
#include "clients/cli/dataset_upload.h"
#include "clients/cli/job_calls.h"
#include "clients/cli/job_watch.h"
#include "clients/cli/image_folder_tar.h"
#include "clients/cli/resume_file.h"
#include "server/app/service_stack.h"

namespace asbuilt::cli {
namespace {

grpc::Status FromError(const Error& error) {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  switch (error.code) {
    case ErrorCode::kNotFound: code = grpc::StatusCode::NOT_FOUND; break;
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kInvalidData:
    case ErrorCode::kUnsupportedFormat: code = grpc::StatusCode::INVALID_ARGUMENT; break;
    case ErrorCode::kFailedPrecondition:
    case ErrorCode::kDegenerate: code = grpc::StatusCode::FAILED_PRECONDITION; break;
    case ErrorCode::kResourceExhausted: code = grpc::StatusCode::RESOURCE_EXHAUSTED; break;
    case ErrorCode::kPermissionDenied: code = grpc::StatusCode::PERMISSION_DENIED; break;
    default: break;
  }
  return grpc::Status(code, error.message);
}

grpc::Status MakeTempDataDir(std::filesystem::path* dir) {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = (std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / "asbuilt-run-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    return grpc::Status(grpc::StatusCode::UNKNOWN, fmt::format("{}: cannot create a temporary data folder: {}",
                                                               pattern, std::strerror(errno)));
  }
  *dir = pattern;
  return grpc::Status::OK;
}

// Removes a temporary data folder on every return path unless it is kept.
class DataDirGuard {
 public:
  DataDirGuard(std::filesystem::path dir, bool remove) : dir_(std::move(dir)), remove_(remove) {}
  ~DataDirGuard() {
    if (!remove_) return;
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    if (ec) spdlog::warn("{}: could not remove the temporary data folder: {}", dir_.string(), ec.message());
  }
  DataDirGuard(const DataDirGuard&) = delete;
  DataDirGuard& operator=(const DataDirGuard&) = delete;

 private:
  std::filesystem::path dir_;
  bool remove_;
};

// Uploads the inputs and builds the request over `connection`: exactly what
// `asbuilt upload` and `asbuilt submit` do.
grpc::Status UploadAndBuildRequest(ClientConnection& connection, const InProcessRunOptions& options,
                                   InProcessRunResult* result, v1::SubmitJobRequest* request) {
  InputPlacement placement;
  if (grpc::Status status = PlaceRunInputs(options.type, options.inputs, &placement); !status.ok()) return status;
  if (grpc::Status status = ApplyJobParamsFlags(options.type, options.params, request); !status.ok()) return status;
  const ResumeStore no_resume{std::filesystem::path()};  // the store is private to this run
  for (const RunInput& input : options.inputs) {
    UploadOptions upload;
    upload.file = input.file;
    upload.kind = input.kind;
    // A folder of photos goes up as the tar archive an image set is.
    std::filesystem::path packed;
    std::error_code ec;
    if (std::filesystem::is_directory(input.file, ec)) {
      packed = std::filesystem::temp_directory_path() /
               ("asbuilt-photos-" + std::to_string(::getpid()) + "-" + std::to_string(result->inputs.size()) + ".tar");
      size_t images = 0;
      if (grpc::Status status = PackImageFolder(input.file, packed, &images); !status.ok()) return status;
      upload.file = packed;
      upload.name = input.file.filename().empty() ? input.file.parent_path().filename().string() + ".tar"
                                                  : input.file.filename().string() + ".tar";
    }
    struct RemovePacked {
      std::filesystem::path path;
      ~RemovePacked() {
        std::error_code ignored;
        if (!path.empty()) std::filesystem::remove(path, ignored);
      }
    } remove_packed{packed};
    upload.progress = options.progress;
    UploadOutcome outcome;
    if (grpc::Status status = UploadDatasetFile(connection, no_resume, upload, &outcome); !status.ok()) return status;
    result->inputs.push_back(outcome.dataset);
  }
  request->add_inputs()->set_dataset_id(result->inputs[placement.primary].id());
  for (const auto& [index, field] : placement.secondary) {
    if (grpc::Status status = SetSecondaryInput(field, result->inputs[index].id(), request); !status.ok()) return status;
  }
  return grpc::Status::OK;
}

grpc::Status RunOverChannel(ClientConnection& connection, const InProcessRunOptions& options,
                            InProcessRunResult* result) {
  v1::SubmitJobRequest request;
  if (grpc::Status status = UploadAndBuildRequest(connection, options, result, &request); !status.ok()) return status;
  v1::Job submitted;
  if (grpc::Status status = SubmitJob(connection, request, &submitted); !status.ok()) return status;
  spdlog::debug("submitted {}", submitted.id());
  WatchOptions watch;
  watch.progress = options.progress;
  if (grpc::Status status = WatchJobToEnd(connection, submitted.id(), watch, &result->job); !status.ok()) return status;
  if (result->job.state() != v1::JOB_STATE_SUCCEEDED) return grpc::Status::OK;
  return FetchJobArtifacts(connection, submitted.id(), options.out_dir, options.progress, &result->artifacts);
}

}  // namespace

grpc::Status RunJobInProcess(const InProcessRunOptions& options, InProcessRunResult* result) {
  *result = InProcessRunResult{};
  const bool temporary = options.data_dir.empty();
  result->data_dir = options.data_dir;
  if (temporary) {
    if (grpc::Status status = MakeTempDataDir(&result->data_dir); !status.ok()) return status;
  }
  result->data_kept = !temporary || options.keep_data;
  DataDirGuard guard(result->data_dir, !result->data_kept);

  app::StackOptions stack_options;
  stack_options.jobs = 1;
  stack_options.threads_per_job = options.threads;
  // Workers are woken on submit; the poll only matters for jobs waiting on others.
  stack_options.poll_interval = std::chrono::milliseconds(200);
  auto stack = app::ServiceStack::Open(result->data_dir, stack_options);
  if (!stack.ok()) return FromError(stack.error());
  if (Status started = (*stack)->Start(); !started.ok()) return FromError(started.error());
  auto server = app::StartInProcessServer(**stack);
  if (!server.ok()) {
    (*stack)->Stop();
    return FromError(server.error());
  }
  grpc::Status status;
  {
    ClientConnection connection(server->channel, "in-process", "", std::chrono::milliseconds(0));
    status = RunOverChannel(connection, options, result);
  }
  server->server->Shutdown();
  (*stack)->Stop();
  server->server.reset();  // the server goes before the stack it serves from
  return status;
}

}  // namespace asbuilt::cli
