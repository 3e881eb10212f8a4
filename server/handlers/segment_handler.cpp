#include "server/handlers/segment_handler.h"

#include <fmt/format.h>

#include "core/cad/label_colours.h"
#include "core/io/cloud_io.h"
#include "core/segmentation/dbscan.h"
#include "core/segmentation/dual_seed_extraction.h"
#include "core/segmentation/surface_preparation.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/measure_cloud_input.h"
#include "server/handlers/measure_params.h"
#include "server/handlers/scratch_file.h"
#include "server/handlers/segment_report.h"
#include "server/inspect/dataset_inspector.h"

namespace asbuilt::handlers {
namespace {

// The segment job's DBSCAN defaults (proto): eps 0.1 m, min_points 10, min_cluster_size 100.
const DbscanOptions kSegmentDbscan{0.1, 10, 100, 0};

struct Segmented {
  std::vector<int32_t> labels;
  std::string parameters;  // JSON text
};

Result<Segmented> GrowRegionsOf(PointCloud& cloud, const v1::SegmentParams& p, int threads, const Progress& progress) {
  SurfacePreparationOptions options;
  options.regions = RegionGrowingFrom(p.region_growing());
  options.regions.threads = threads;
  auto prepared = PrepareSurfaces(cloud, options, progress);
  if (!prepared.ok()) return prepared.error();
  const auto& r = options.regions;
  return Segmented{prepared->regions.labels,
                   fmt::format(R"({{"k": {}, "smoothness_deg": {}, "curvature_threshold": {}, "min_region_size": {}}})",
                               r.k, r.smoothness_deg, prepared->regions.curvature_threshold, r.min_region_size)};
}

Result<Segmented> ClusterOf(const PointCloud& cloud, const v1::SegmentParams& p, int threads, const Progress& progress) {
  DbscanOptions options = DbscanFrom(p.dbscan(), kSegmentDbscan);
  options.threads = threads;
  auto clusters = ClusterDbscan(cloud.positions(), options, progress);
  if (!clusters.ok()) return clusters.error();
  return Segmented{std::move(clusters->labels),
                   fmt::format(R"({{"eps": {}, "min_points": {}, "min_cluster_size": {}}})", options.eps,
                               options.min_points, options.min_cluster_size)};
}

Status WriteLabelledCloud(jobs::JobContext& context, PointCloud cloud, const std::vector<int32_t>& labels) {
  cloud.normals().clear();
  cloud.curvature().clear();
  cloud.labels() = labels;
  if (auto st = cad::ColourByLabel(cloud, labels); !st.ok()) return st;
  ScratchFile file(context.blobs(), context.job().id, "labelled.ply");
  if (auto st = io::WritePointCloud(file.path().string(), cloud); !st.ok()) return st;
  auto artifact = context.WriteArtifactFile("labelled.ply", inspect::MediaTypeForFormat("ply"), file.path());
  return artifact.ok() ? Status::Ok() : Status(artifact.error());
}

}  // namespace

Status SegmentHandler::Run(jobs::JobContext& context) {
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const v1::SegmentParams& params = request->params().segment();
  auto seeds = DualSeedsFrom(*request);
  if (!seeds.ok()) return seeds.error();
  auto input = ResolveJobInput(context.store(), context.blobs(), request->inputs(0), "inputs[0]");
  if (!input.ok()) return input.error();
  const Progress& progress = context.progress();
  auto cloud = ReadInputCloud(*input, progress.Sub(0.0, 0.1));
  if (!cloud.ok()) return cloud.error();
  SegmentReport report;
  report.input = input->display_name;
  if (*seeds) {
    DualSeedOptions dual;
    dual.ground = GroundFrom(params.ground());
    dual.component = DbscanFrom(params.component(), dual.component);
    dual.threads = context.threads();
    auto extracted = ExtractComponent(*cloud, (*seeds)->ground, (*seeds)->component, dual, progress.Sub(0.1, 0.4));
    if (!extracted.ok()) return MakeError(extracted.error().code, DescribeInput(*input) + ": " + extracted.error().message);
    report.ground_points_removed = extracted->ground_points;
    *cloud = cloud->Gather(extracted->component);
  }
  const bool regions = params.method() == v1::SEGMENT_METHOD_REGION_GROWING;
  report.method = regions ? "region_growing" : "dbscan";
  auto segmented = regions ? GrowRegionsOf(*cloud, params, context.threads(), progress.Sub(0.4, 0.9))
                           : ClusterOf(*cloud, params, context.threads(), progress.Sub(0.4, 0.9));
  if (!segmented.ok()) return MakeError(segmented.error().code, DescribeInput(*input) + ": " + segmented.error().message);
  report.parameters = segmented->parameters;
  report.points = cloud->size();
  report.unlabelled = static_cast<uint64_t>(std::count(segmented->labels.begin(), segmented->labels.end(), -1));
  report.segments = SummariseSegments(*cloud, segmented->labels, regions);
  (void)context.AddMessage(storage::MessageLevel::kInfo,
                           fmt::format("{}: {} segments over {} points ({} unlabelled)", report.method,
                                       report.segments.size(), report.points, report.unlabelled));
  if (!progress.Update("write", 0.9)) return MakeError(ErrorCode::kCancelled, "cancelled during write");
  if (auto st = WriteLabelledCloud(context, *cloud, segmented->labels); !st.ok()) return st;
  auto json = SegmentReportJson(report, cloud->origin());
  if (!json.ok()) return json.error();
  auto artifact = context.WriteArtifact("segments.json", "application/json", *json);
  return artifact.ok() ? Status::Ok() : Status(artifact.error());
}

}  // namespace asbuilt::handlers
