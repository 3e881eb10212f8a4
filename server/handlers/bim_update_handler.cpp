#include "server/handlers/bim_update_handler.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/job_params.pb.h"
#include "core/bim_update/bim_update_report.h"
#include "core/bim_update/deviation_plan.h"
#include "core/cad/label_colours.h"
#include "core/io/cloud_io.h"
#include "server/handlers/bim_update_options.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/measure_cloud_input.h"
#include "server/handlers/output_dataset.h"
#include "server/handlers/scratch_file.h"
#include "server/inspect/dataset_inspector.h"
#include "server/storage/safe_names.h"

namespace asbuilt::handlers {
namespace {

Result<std::string> ReadWholeBlob(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return MakeError(ErrorCode::kIoError, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return MakeError(ErrorCode::kIoError, "cannot read");
  return text.str();
}

// "Heizung.ifc" -> "Heizung_updated.ifc": the updated model is named after the design.
std::string UpdatedName(const std::string& design_file_name) {
  std::string stem = std::filesystem::path(design_file_name).stem().string();
  if (stem.empty()) stem = "design";
  stem += "_updated.ifc";
  return stem;
}

void Summarise(jobs::JobContext& context, const bim::BimUpdateResult& r) {
  const bim::RegistrationSummary& g = r.registration;
  (void)context.AddMessage(storage::MessageLevel::kInfo,
                           fmt::format("registration ({}): coarse rmse {:.1f} mm, ICP rmse {:.1f} mm, fitness {:.2f}",
                                       g.method, g.coarse_rmse * 1e3, g.fine_rmse * 1e3, g.fine_fitness));
  const bim::VerdictSummary& s = r.summary;
  (void)context.AddMessage(storage::MessageLevel::kInfo,
                           fmt::format("{} design components: {} confirmed, {} corrected, {} missing; {} extra "
                                       "scanned; mean deviation {:.1f} mm",
                                       r.design.components.size(), s.confirmed, s.corrected, s.missing, s.extra,
                                       s.mean_deviation * 1e3));
  for (const std::string& note : r.design.notes) (void)context.AddMessage(storage::MessageLevel::kWarning, note);
}

// classes.ply is also a dataset of its own (inspected like an upload), so
// the dashboard can open it with its class palette and the components.
Status RegisterClassesCloud(jobs::JobContext& context, const ResolvedInput& scan, const std::filesystem::path& file,
                            const storage::ArtifactRecord& artifact) {
  auto metadata = inspect::InspectDataset(storage::DatasetKind::kPointCloud, file);
  if (!metadata.ok())
    return MakeError(ErrorCode::kInternal, "classes.ply does not inspect: " + metadata.error().message);
  OutputDataset dataset;
  dataset.id = storage::NewId(storage::IdKind::kDataset);
  std::string fallback = "classes of ";
  fallback += context.job().id;
  dataset.name = DerivedName(scan.display_name, " (bim_update classes)", fallback);
  dataset.kind = storage::DatasetKind::kPointCloud;
  dataset.file_name = DerivedName(std::filesystem::path(scan.file_name).stem().string(), "-classes.ply", "classes.ply");
  dataset.metadata = metadata->SerializeAsString();
  auto registered = RegisterOutputDataset(context, dataset, artifact);
  return registered.ok() ? Status::Ok() : Status(registered.error());
}

Status WriteClassesCloud(jobs::JobContext& context, const ResolvedInput& scan, PointCloud&& cloud,
                         const bim::AsBuiltModel& m) {
  cloud.normals().clear();
  cloud.curvature().clear();
  cloud.labels().resize(cloud.size());
  for (size_t i = 0; i < cloud.size() && i < m.point_class.size(); ++i)
    cloud.labels()[i] = static_cast<int32_t>(m.point_class[i]);
  if (m.instance.size() == cloud.size()) cloud.object_ids() = m.instance;
  if (auto st = cad::ColourByLabel(cloud, cloud.labels()); !st.ok()) return st;
  ScratchFile file(context.blobs(), context.job().id, "classes.ply");
  if (auto st = io::WritePointCloud(file.path().string(), cloud); !st.ok()) return st;
  auto artifact = context.WriteArtifactFile("classes.ply", inspect::MediaTypeForFormat("ply"), file.path());
  if (!artifact.ok()) return artifact.error();
  return RegisterClassesCloud(context, scan, file.path(), *artifact);
}

Status WriteOutputs(jobs::JobContext& context, const bim::BimUpdateResult& r, const std::string& ifc_name) {
  auto ifc = context.WriteArtifact(ifc_name, "application/x-step", r.updated_ifc);
  if (!ifc.ok()) return ifc.error();
  auto report = context.WriteArtifact("report.json", "application/json", bim::BimUpdateReportJson(r));
  if (!report.ok()) return report.error();
  auto png = bim::DrawDeviationPlan(r);
  if (!png.ok()) return png.error();
  auto plan = context.WriteArtifact("deviation.png", "image/png", *png);
  return plan.ok() ? Status::Ok() : Status(plan.error());
}

}  // namespace

Status BimUpdateHandler::Run(jobs::JobContext& context) {
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const v1::BimUpdateParams& params = request->params().bim_update();
  auto scan_input = ResolveJobInput(context.store(), context.blobs(), request->inputs(0), "inputs[0]");
  if (!scan_input.ok()) return scan_input.error();
  auto design_input = ResolveJobInput(context.store(), context.blobs(), params.design(), "params.bim_update.design");
  if (!design_input.ok()) return design_input.error();
  const Progress& progress = context.progress();
  // Parsed under the dataset's file name, so errors name it and not its blob.
  auto design_text = ReadWholeBlob(design_input->path);
  if (!design_text.ok()) return MakeError(ErrorCode::kIoError, DescribeInput(*design_input) + ": cannot be read");
  auto design_file = bim::Step21File::Parse(std::move(*design_text), design_input->file_name);
  if (!design_file.ok()) return design_file.error();
  auto scan = ReadInputCloud(*scan_input, progress.Sub(0.0, 0.1));
  if (!scan.ok()) return scan.error();
  bim::BimUpdateOptions options = BimUpdateOptionsFrom(params, context.threads());
  options.design_name = design_input->file_name;
  // GlobalIds of added components from the inputs, not the job: a re-run on
  // the same scan and design updates the same objects in a BIM tool.
  options.verdict.guid_key = "asbuilt/bim_update/";
  options.verdict.guid_key += scan_input->sha256;
  options.verdict.guid_key += "/";
  options.verdict.guid_key += design_input->sha256;
  auto result = bim::RunBimUpdate(std::move(*scan), *design_file, options, progress.Sub(0.1, 0.9));
  if (!result.ok()) return result.error();  // "<stage>: reason" (the design's errors name its file)
  Summarise(context, *result);
  if (Status st = WriteOutputs(context, *result, UpdatedName(design_input->file_name)); !st.ok()) return st;
  return WriteClassesCloud(context, *scan_input, std::move(result->scan), result->as_built);
}

}  // namespace asbuilt::handlers
