#include "server/handlers/fit_pipes_outputs.h"

#include <fmt/format.h>

#include "core/bim/ifc4_pipe_writer.h"
#include "core/cad/label_colours.h"
#include "core/cad/step_writer.h"
#include "core/io/cloud_io.h"
#include "server/handlers/fit_pipes_report.h"
#include "server/handlers/scratch_file.h"
#include "server/inspect/dataset_inspector.h"

namespace asbuilt::handlers {
namespace {

struct GlobalSegment {
  std::string name;
  Eigen::Vector3d start;
  Eigen::Vector3d direction;
  double radius = 0.0;
  double length = 0.0;
  const FittedPipe* pipe = nullptr;
  size_t inliers = 0;
};

// Only confident pipes (and flagged ones that still have a fit) become
// geometry; refusals appear in the report alone.
std::vector<GlobalSegment> Segments(const PreparedCloud& prepared, const std::vector<FittedPipe>& pipes) {
  std::vector<GlobalSegment> out;
  for (const auto& pipe : pipes) {
    if (!pipe.has_fit) continue;
    for (size_t s = 0; s < pipe.segments.size(); ++s) {
      const auto& seg = pipe.segments[s].segment;
      GlobalSegment g;
      g.name = SegmentName(pipe, s);
      g.direction = seg.cylinder.direction.normalized();
      g.start = prepared.cloud.origin() + seg.cylinder.point + seg.start * g.direction;
      g.radius = seg.cylinder.radius;
      g.length = seg.end - seg.start;
      g.pipe = &pipe;
      g.inliers = pipe.segments[s].inliers.size();
      out.push_back(g);
    }
  }
  return out;
}

Status WriteStepArtifact(jobs::JobContext& context, const std::vector<GlobalSegment>& segments) {
  cad::StepModel model;
  for (const auto& s : segments) {
    cad::CylinderSolid solid;
    solid.name = s.name;
    solid.start = s.start;
    solid.direction = s.direction;
    solid.radius = s.radius;
    solid.length = s.length;
    model.cylinders.push_back(solid);
  }
  if (model.cylinders.empty()) return Status::Ok();  // nothing to model: the report says why
  ScratchFile file(context.blobs(), context.job().id, "pipes.step");
  if (auto st = cad::WriteStep(file.path().string(), model); !st.ok()) return st;
  auto artifact = context.WriteArtifactFile("pipes.step", "model/step", file.path());
  if (!artifact.ok()) return artifact.error();
  return Status::Ok();
}

Status WriteIfcArtifact(jobs::JobContext& context, const PreparedCloud& prepared, const ResolvedInput& input,
                        const std::vector<GlobalSegment>& segments) {
  std::vector<bim::IfcPipe> pipes;
  for (const auto& s : segments) {
    bim::IfcPipe p;
    p.id = s.name;
    p.start = s.start;
    p.direction = s.direction;
    p.radius = s.radius;
    p.length = s.length;
    if (s.pipe->snap.snapped()) {
      p.nominal_diameter_m = s.pipe->snap.size->nominal_size_m;
      p.outside_diameter_m = s.pipe->snap.size->outside_diameter_m;
      p.standard = s.pipe->snap.size->standard;
      p.nominal_size = s.pipe->snap.size->nominal;
    }
    p.rms_m = s.pipe->fit.rms_m;
    p.max_deviation_m = s.pipe->fit.max_deviation_m;
    p.inliers = static_cast<int64_t>(s.inliers);
    pipes.push_back(std::move(p));
  }
  if (pipes.empty()) return Status::Ok();
  bim::IfcProjectInfo info;
  info.project_name = "AsBuilt pipes of " + input.display_name;
  info.origin = prepared.cloud.origin();
  info.crs = prepared.cloud.coordinate_system().crs;
  info.guid_key = context.job().id;
  auto text = bim::Ifc4PipesText(pipes, info);
  if (!text.ok()) return text.error();
  auto artifact = context.WriteArtifact("pipes.ifc", "application/x-step", *text);
  if (!artifact.ok()) return artifact.error();
  return Status::Ok();
}

Status WriteInliersArtifact(jobs::JobContext& context, const PreparedCloud& prepared,
                            const std::vector<FittedPipe>& pipes) {
  PointCloud cloud = prepared.cloud;
  std::vector<int32_t> labels(cloud.size(), -1);
  int32_t next = 0;
  for (const auto& pipe : pipes) {
    if (!pipe.has_fit) continue;
    for (const auto& seg : pipe.segments) {
      for (uint32_t i : seg.inliers) labels[i] = next;
    }
    ++next;
  }
  cloud.labels() = labels;
  if (auto st = cad::ColourByLabel(cloud, labels); !st.ok()) return st;
  ScratchFile file(context.blobs(), context.job().id, "inliers.ply");
  if (auto st = io::WritePointCloud(file.path().string(), cloud); !st.ok()) return st;
  auto artifact = context.WriteArtifactFile("inliers.ply", inspect::MediaTypeForFormat("ply"), file.path());
  if (!artifact.ok()) return artifact.error();
  return Status::Ok();
}

}  // namespace

std::string SegmentName(const FittedPipe& pipe, size_t segment) {
  return pipe.segments.size() <= 1 ? pipe.id : fmt::format("{}.{}", pipe.id, segment + 1);
}

Status WriteFitPipesOutputs(jobs::JobContext& context, const PreparedCloud& prepared, const ResolvedInput& input,
                            const std::vector<FittedPipe>& pipes, const Progress& progress) {
  const std::vector<GlobalSegment> segments = Segments(prepared, pipes);
  if (!progress.Update("write step", 0.0)) return MakeError(ErrorCode::kCancelled, "cancelled during write");
  if (auto st = WriteStepArtifact(context, segments); !st.ok()) return st;
  if (!progress.Update("write ifc", 0.3)) return MakeError(ErrorCode::kCancelled, "cancelled during write");
  if (auto st = WriteIfcArtifact(context, prepared, input, segments); !st.ok()) return st;
  if (!progress.Update("write inliers", 0.5)) return MakeError(ErrorCode::kCancelled, "cancelled during write");
  if (auto st = WriteInliersArtifact(context, prepared, pipes); !st.ok()) return st;
  if (!progress.Update("write report", 0.9)) return MakeError(ErrorCode::kCancelled, "cancelled during write");
  auto json = FitPipesReportJson(prepared, input, pipes);
  if (!json.ok()) return json.error();
  auto report = context.WriteArtifact("report.json", "application/json", *json);
  if (!report.ok()) return report.error();
  return Status::Ok();
}

}  // namespace asbuilt::handlers
