#include "server/handlers/reconstruct_outputs.h"

#include <fmt/format.h>

#include <chrono>

#include "asbuilt/v1/datasets.pb.h"
#include "core/io/cloud_io.h"
#include "server/handlers/output_dataset.h"
#include "server/handlers/reconstruct_report.h"
#include "server/handlers/scratch_file.h"
#include "server/inspect/dataset_inspector.h"
#include "server/storage/safe_names.h"

namespace asbuilt::handlers {
namespace {

Error Cancelled() { return MakeError(ErrorCode::kCancelled, "reconstruct cancelled while writing its outputs"); }

Result<storage::ArtifactRecord> WriteCloudArtifact(jobs::JobContext& context, const std::string& name,
                                                   const PointCloud& cloud) {
  ScratchFile file(context.blobs(), context.job().id, name);
  // kAuto precision: float32 while that keeps millimetres (ENU metres
  // around the photos), float64 beyond.
  if (auto st = io::WritePointCloud(file.path().string(), cloud); !st.ok()) {
    return MakeError(st.error().code, name + ": " + st.error().message);
  }
  return context.WriteArtifactFile(name, inspect::MediaTypeForFormat("ply"), file.path());
}

// The dense cloud as a dataset of its own, inspected like an upload.
Result<std::string> RegisterDense(jobs::JobContext& context, const ResolvedInput& input, const PointCloud& cloud,
                                  const storage::ArtifactRecord& artifact) {
  ScratchFile file(context.blobs(), context.job().id, "dense-inspect.ply");
  if (auto st = io::WritePointCloud(file.path().string(), cloud); !st.ok()) return st.error();
  auto metadata = inspect::InspectDataset(storage::DatasetKind::kPointCloud, file.path());
  if (!metadata.ok()) return MakeError(ErrorCode::kInternal, "the dense cloud does not inspect: " + metadata.error().message);
  OutputDataset dataset;
  dataset.id = storage::NewId(storage::IdKind::kDataset);
  dataset.name = DerivedName(input.display_name, " (dense)", "dense cloud of " + context.job().id);
  dataset.kind = storage::DatasetKind::kPointCloud;
  dataset.file_name = DerivedName(std::filesystem::path(input.file_name).stem().string(), "-dense.ply", "dense.ply");
  dataset.metadata = metadata->SerializeAsString();
  auto registered = RegisterOutputDataset(context, dataset, artifact);
  if (!registered.ok()) return registered.error();
  return registered->id;
}

}  // namespace

Status WriteReconstructOutputs(jobs::JobContext& context, const ResolvedInput& input,
                               const reconstruction::ReconstructionResult& result,
                               const std::vector<std::string>& skipped, double seconds_so_far,
                               const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!progress.Update("write", 0.0)) return Cancelled();
  ReconstructSummary summary;
  summary.input = &input;
  summary.result = &result;
  summary.skipped = skipped;
  if (!result.dense_cloud.empty()) {
    auto dense = WriteCloudArtifact(context, "dense.ply", result.dense_cloud);
    if (!dense.ok()) return dense.error();
    if (!progress.Update("register", 0.4)) return Cancelled();
    auto id = RegisterDense(context, input, result.dense_cloud, *dense);
    if (!id.ok()) return id.error();
    summary.dense_dataset_id = *id;
  }
  if (!progress.Update("write", 0.7)) return Cancelled();
  auto sparse = WriteCloudArtifact(context, "sparse.ply", result.sparse_cloud);
  if (!sparse.ok()) return sparse.error();
  auto cameras = context.WriteArtifact("cameras.json", "application/json", CamerasJson(result));
  if (!cameras.ok()) return cameras.error();
  summary.total_seconds = seconds_so_far + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto report = context.WriteArtifact("report.json", "application/json", ReconstructReportJson(summary));
  if (!report.ok()) return report.error();
  progress.Update("write", 1.0);
  return Status::Ok();
}

}  // namespace asbuilt::handlers
