#include "server/handlers/preprocess_handler.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "core/io/cloud_io.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/output_dataset.h"
#include "server/handlers/preprocess_plan.h"
#include "server/handlers/preprocess_report.h"
#include "server/handlers/scratch_file.h"
#include "server/inspect/dataset_inspector.h"
#include "server/storage/safe_names.h"

namespace asbuilt::handlers {
namespace {

using Clock = std::chrono::steady_clock;

// Progress weights of the handler's own stages, in the unit of
// PreprocessWork (one binary read of the cloud). "register" inspects the
// written file (one more read) and copies it into the blob store.
constexpr double kReadWork = 1.0;
constexpr double kWriteWork = 1.0;
constexpr double kRegisterWork = 1.5;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

Error Cancelled(std::string_view stage) {
  return MakeError(ErrorCode::kCancelled, "preprocess cancelled during " + std::string(stage));
}

// The readers and writers name their stages by format ("read ply"); the job
// reports one name per stage.
Progress Renamed(const Progress& parent, std::string stage) {
  return Progress([parent, stage = std::move(stage)](std::string_view, double fraction) {
    return parent.Update(stage, fraction);
  }, std::chrono::milliseconds(0));  // the job's progress throttles
}

// Messages are for the user watching; a store that cannot take one does not
// stop the job.
void Note(jobs::JobContext& context, storage::MessageLevel level, const std::string& text) {
  if (Status s = context.AddMessage(level, text); !s.ok()) {
    spdlog::warn("job {}: message not recorded: {}", context.job().id, s.error().ToString());
  }
}

// Fractions of the job at which each stage ends.
struct StageBounds {
  double read_end = 0.0;
  double chain_end = 0.0;
  double write_end = 0.0;
};

StageBounds StageBoundsFor(const PreprocessOptions& options) {
  const double chain = PreprocessWork(options);
  const double total = kReadWork + chain + kWriteWork + kRegisterWork;
  StageBounds b;
  b.read_end = kReadWork / total;
  b.chain_end = (kReadWork + chain) / total;
  b.write_end = (kReadWork + chain + kWriteWork) / total;
  return b;
}

Result<ResolvedInput> PointCloudInput(jobs::JobContext& context, const v1::SubmitJobRequest& request) {
  if (request.inputs_size() != 1) {
    return MakeError(ErrorCode::kInvalidArgument, "inputs: a preprocess job takes exactly one point cloud, got " +
                                                      std::to_string(request.inputs_size()) + " inputs");
  }
  auto input = ResolveJobInput(context.store(), context.blobs(), request.inputs(0), "inputs[0]");
  if (!input.ok()) return input.error();
  if (input->kind != storage::DatasetKind::kPointCloud) {
    const std::string kind = input->kind ? std::string(storage::DatasetKindName(*input->kind))
                                         : "not a point cloud (media type " + input->media_type + ")";
    return MakeError(ErrorCode::kFailedPrecondition,
                     "inputs[0]: preprocess needs a point cloud; " + DescribeInput(*input) + " is " + kind);
  }
  return input;
}

// Reads the input. Non-finite points are always counted (read with kDrop);
// when they may not be dropped, a second read with kError gives the reader's
// own error naming the byte offset of the first one. If that read succeeds,
// the reader dropped them as the format's "no return" marker (organized
// PCD), which is no fault of the file.
Result<io::ReadResult> ReadInput(const ResolvedInput& input, bool drop_non_finite, const Progress& progress) {
  io::ReadOptions options;
  options.non_finite = io::NonFinitePolicy::kDrop;
  options.progress = progress;
  auto read = io::ReadPointCloud(input.path.string(), options);
  if (!read.ok()) return MakeError(read.error().code, DescribeInput(input) + ": " + read.error().message);
  const uint64_t dropped = read->report.non_finite_dropped;
  if (dropped == 0 || drop_non_finite) return read;
  auto strict = io::ReadPointCloud(input.path.string(), {});
  if (strict.ok()) return read;
  return MakeError(ErrorCode::kInvalidData,
                   fmt::format("{}: {} points have a NaN/Inf coordinate ({}); set "
                               "params.preprocess.drop_non_finite to drop them",
                               DescribeInput(input), dropped, strict.error().message));
}

void NoteSteps(jobs::JobContext& context, const PreprocessReport& report, const PreprocessPlan& plan) {
  using storage::MessageLevel;
  for (const PreprocessStep& step : report.steps) {
    if (step.skipped) {
      Note(context, MessageLevel::kWarning, step.name + " skipped: " + step.skip_reason);
      continue;
    }
    const size_t removed = step.points_in - step.points_out;
    const double percent = step.points_in > 0 ? 100.0 * static_cast<double>(removed) / step.points_in : 0.0;
    if (step.name == "duplicates" && report.duplicates) {
      Note(context, MessageLevel::kInfo, fmt::format("removed {} near-duplicate points ({:.1f}%, tolerance {:.3f} mm)",
                                                     removed, percent, 1000.0 * report.duplicates->tolerance));
    } else if (step.name == "voxel") {
      Note(context, MessageLevel::kInfo,
           fmt::format("voxel grid {:.1f} mm: {} -> {} points", 1000.0 * plan.options.voxel_size, step.points_in,
                       step.points_out));
    } else if (step.name == "outliers") {
      Note(context, MessageLevel::kInfo, fmt::format("removed {} outliers ({:.1f}%)", removed, percent));
    } else if (step.name == "normals" && report.normals) {
      const NormalReport& n = report.normals.value();
      Note(context, n.invalid > 0 ? MessageLevel::kWarning : MessageLevel::kInfo,
           fmt::format("normals ({}): radius {:.2f} mm, {:.1f} neighbours on average, {} points without a normal",
                       plan.normals_mode, 1000.0 * n.radius, n.mean_neighbors, n.invalid));
    }
  }
}

// Everything after the chain: write, inspect, store the artifacts, register
// the dataset. The last cancel check is before the first artifact.
class OutputStage {
 public:
  OutputStage(jobs::JobContext& context, PreprocessOutcome& outcome, const StageBounds& bounds)
      : context_(context), outcome_(outcome), bounds_(bounds),
        file_(context.blobs(), context.job().id, "cloud." + outcome.plan.extension) {}

  Status Run(PointCloud& cloud) {
    if (Status s = Write(cloud); !s.ok()) return s;
    auto metadata = Inspect();
    if (!metadata.ok()) return metadata.error();
    return Store(*metadata);
  }

 private:
  Status Write(PointCloud& cloud) {
    const Progress& progress = context_.progress();
    if (!progress.Update("write", bounds_.chain_end)) return Cancelled("write");
    const auto start = Clock::now();
    StoreOriginalIndexAsField(cloud);
    io::WriteOptions options;
    options.progress = Renamed(progress.Sub(bounds_.chain_end, bounds_.write_end), "write");
    if (Status s = io::WritePointCloud(file_.path().string(), cloud, options); !s.ok()) {
      return s.error().code == ErrorCode::kCancelled ? s : MakeError(s.error().code, "write: " + s.error().message);
    }
    outcome_.write_seconds = SecondsSince(start);
    outcome_.origin = cloud.origin();
    outcome_.crs = cloud.coordinate_system().crs;
    outcome_.bounds = cloud.GlobalBounds();
    outcome_.has_normals = cloud.has_normals();
    return Status::Ok();
  }

  Result<v1::DatasetMetadata> Inspect() {
    const Progress& progress = context_.progress();
    if (!progress.Update("register", bounds_.write_end)) return Cancelled("register");
    const auto start = Clock::now();
    auto metadata = inspect::InspectDataset(storage::DatasetKind::kPointCloud, file_.path(),
                                            Renamed(progress.Sub(bounds_.write_end, 1.0), "register"));
    if (!metadata.ok()) {
      if (metadata.error().code == ErrorCode::kCancelled) return metadata.error();
      // Our own writer's file refused by our own inspector: a bug, not bad input.
      return MakeError(ErrorCode::kInternal, "the written cloud does not inspect: " + metadata.error().message);
    }
    outcome_.inspect_seconds = SecondsSince(start);
    return metadata;
  }

  Status Store(const v1::DatasetMetadata& metadata) {
    const std::string artifact_name = "cloud." + outcome_.plan.extension;
    outcome_.media_type = inspect::MediaTypeForFormat(metadata.format());
    auto cloud = context_.WriteArtifactFile(artifact_name, outcome_.media_type, file_.path());
    if (!cloud.ok()) return cloud.error();
    outcome_.artifact_name = cloud->name;
    outcome_.sha256 = cloud->sha256;
    outcome_.size = cloud->size;

    OutputDataset dataset;
    dataset.id = storage::NewId(storage::IdKind::kDataset);
    dataset.name = DerivedName(outcome_.input.display_name, " (preprocessed)", "cloud of " + context_.job().id);
    dataset.kind = storage::DatasetKind::kPointCloud;
    const std::string stem = std::filesystem::path(outcome_.input.file_name).stem().string();
    dataset.file_name = DerivedName(stem, "-preprocessed." + outcome_.plan.extension, artifact_name);
    dataset.metadata = metadata.SerializeAsString();
    outcome_.dataset_id = dataset.id;
    outcome_.dataset_name = dataset.name;

    auto report = context_.WriteArtifact("report.json", "application/json", PreprocessReportJson(outcome_));
    if (!report.ok()) return report.error();
    auto registered = RegisterOutputDataset(context_, dataset, *cloud);
    if (!registered.ok()) return registered.error();
    Note(context_, storage::MessageLevel::kInfo,
         fmt::format("registered dataset {} ({}): {} points", registered->id, registered->name,
                     outcome_.chain.output_points));
    return Status::Ok();
  }

  jobs::JobContext& context_;
  PreprocessOutcome& outcome_;
  StageBounds bounds_;
  ScratchFile file_;
};

}  // namespace

Status PreprocessHandler::Run(jobs::JobContext& context) {
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const auto params_case = request->params().params_case();
  if (params_case != v1::JobParams::kPreprocess && params_case != v1::JobParams::PARAMS_NOT_SET) {
    return MakeError(ErrorCode::kInvalidArgument, "params: a preprocess job takes params.preprocess");
  }
  PreprocessOutcome outcome;
  outcome.job_id = context.job().id;
  auto plan = PlanPreprocess(request->params().preprocess(), context.threads());
  if (!plan.ok()) return plan.error();
  outcome.plan = std::move(plan.value());
  auto input = PointCloudInput(context, *request);
  if (!input.ok()) return input.error();
  outcome.input = std::move(input.value());
  const StageBounds bounds = StageBoundsFor(outcome.plan.options);
  const Progress& progress = context.progress();

  if (!progress.Update("read", 0.0)) return Cancelled("read");
  const auto read_start = Clock::now();
  auto read = ReadInput(outcome.input, outcome.plan.options.drop_non_finite,
                        Renamed(progress.Sub(0.0, bounds.read_end), "read"));
  if (!read.ok()) return read.error();
  outcome.read_seconds = SecondsSince(read_start);
  outcome.read = read->report;
  PointCloud cloud = std::move(read->cloud);
  Note(context, storage::MessageLevel::kInfo,
       fmt::format("read {} points ({}) from {}", cloud.size(), outcome.read.format, DescribeInput(outcome.input)));
  for (const std::string& warning : outcome.read.warnings) Note(context, storage::MessageLevel::kWarning, warning);
  if (outcome.read.non_finite_dropped > 0) {
    Note(context, storage::MessageLevel::kWarning,
         fmt::format("non-finite points found: {}, dropped", outcome.read.non_finite_dropped));
  }

  auto chain = RunPreprocess(cloud, outcome.plan.options, progress.Sub(bounds.read_end, bounds.chain_end));
  if (!chain.ok()) {
    const Error& e = chain.error();
    return e.code == ErrorCode::kCancelled ? e : MakeError(e.code, DescribeInput(outcome.input) + ": " + e.message);
  }
  outcome.chain = std::move(chain.value());
  NoteSteps(context, outcome.chain, outcome.plan);

  OutputStage output(context, outcome, bounds);
  return output.Run(cloud);
}

}  // namespace asbuilt::handlers
