#include "server/handlers/preprocess_report.h"

#include <nlohmann/json.hpp>

namespace asbuilt::handlers {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

size_t StepInput(const PreprocessOutcome& o, const std::string& name) {
  for (const PreprocessStep& s : o.chain.steps) {
    if (s.name == name) return s.points_in;
  }
  return 0;
}

json InputJson(const PreprocessOutcome& o) {
  const ResolvedInput& in = o.input;
  json j;
  j["source"] = in.source == ResolvedInput::Source::kDataset ? "dataset" : "artifact";
  if (!in.dataset_id.empty()) j["dataset_id"] = in.dataset_id;
  if (in.source == ResolvedInput::Source::kArtifact) {
    j["job_id"] = in.job_id;
    j["artifact_name"] = in.artifact_name;
  }
  j["name"] = in.display_name;
  j["file_name"] = in.file_name;
  j["sha256"] = in.sha256;
  j["size_bytes"] = in.size;
  j["format"] = o.read.format;
  j["declared_points"] = o.read.declared_points;
  j["points_read"] = o.read.points_read;
  j["non_finite_dropped_by_reader"] = o.read.non_finite_dropped;
  j["warnings"] = o.read.warnings;
  return j;
}

json NormalsParameters(const PreprocessOutcome& o) {
  json j;
  j["mode"] = o.plan.normals_mode;
  if (!o.plan.options.estimate_normals) return j;
  const NeighborhoodOptions& nb = o.plan.options.normals.neighborhood;
  if (o.chain.normals) {
    j["radius_m"] = o.chain.normals->radius;  // derived for auto, 0 for knn
    j["k"] = o.chain.normals->k;              // k for knn, else the neighbour cap
  } else {
    j["k"] = nb.k;
    j["radius_m"] = nb.radius;
  }
  j["model"] = o.plan.options.normals.model == NormalModel::kQuadric ? "quadric" : "plane";
  if (o.plan.options.normals.viewpoint) j["viewpoint"] = Vec(*o.plan.options.normals.viewpoint);
  return j;
}

json ParametersJson(const PreprocessOutcome& o) {
  const PreprocessOptions& p = o.plan.options;
  json j;
  j["drop_non_finite"] = p.drop_non_finite;
  j["remove_duplicates"] = p.remove_duplicates;
  if (p.remove_duplicates) {
    j["duplicate_tolerance_m"] = o.chain.duplicates ? o.chain.duplicates->tolerance : p.duplicates.tolerance;
    j["duplicate_tolerance_derived"] = p.duplicates.tolerance == 0.0;
  }
  j["voxel_size_m"] = p.voxel_size;
  j["remove_outliers"] = p.remove_outliers;
  if (p.remove_outliers) j["outliers"] = {{"k", p.outliers.k}, {"std_ratio", p.outliers.std_ratio}};
  j["normals"] = NormalsParameters(o);
  j["morton_sort"] = p.morton_sort;
  j["output_format"] = o.plan.extension;
  j["threads"] = p.threads;
  return j;
}

json StepsJson(const PreprocessOutcome& o) {
  json steps = json::array();
  steps.push_back({{"name", "read"}, {"points_in", o.read.declared_points}, {"points_out", o.chain.input_points},
                   {"seconds", o.read_seconds}});
  for (const PreprocessStep& s : o.chain.steps) {
    json step = {{"name", s.name},
                 {"points_in", s.points_in},
                 {"points_out", s.points_out},
                 {"removed", s.points_in - s.points_out},
                 {"seconds", s.seconds}};
    if (s.skipped) {
      step["skipped"] = true;
      step["skip_reason"] = s.skip_reason;
    }
    steps.push_back(std::move(step));
  }
  steps.push_back({{"name", "write"}, {"points_in", o.chain.output_points}, {"points_out", o.chain.output_points},
                   {"seconds", o.write_seconds}});
  steps.push_back({{"name", "inspect"}, {"seconds", o.inspect_seconds}});
  return steps;
}

json ResultsJson(const PreprocessOutcome& o) {
  json j;
  j["non_finite_dropped"] = o.chain.non_finite;
  if (o.chain.duplicates) {
    j["duplicates"] = {{"removed", o.chain.duplicates->removed}, {"tolerance_m", o.chain.duplicates->tolerance}};
  }
  if (o.chain.outliers) {
    const OutlierResult& r = o.chain.outliers.value();
    const size_t in = StepInput(o, "outliers");
    j["outliers"] = {{"removed", r.outliers},
                     {"fraction", in > 0 ? static_cast<double>(r.outliers) / static_cast<double>(in) : 0.0},
                     {"mean_distance_m", r.mean_distance},
                     {"stddev_distance_m", r.stddev_distance},
                     {"threshold_m", r.threshold}};
  }
  if (o.chain.normals) {
    const NormalReport& n = o.chain.normals.value();
    j["normals"] = {{"radius_m", n.radius},
                    {"k", n.k},
                    {"without_normal", n.invalid},
                    {"sparse_fallback", n.sparse_fallback},
                    {"mean_neighbors", n.mean_neighbors}};
  }
  if (o.chain.scale) {
    j["scale"] = {{"of", "output"},
                  {"spacing_m", o.chain.scale->spacing},
                  {"noise_m", o.chain.scale->noise},
                  {"samples", o.chain.scale->samples}};
  } else {
    j["scale"] = {{"of", "output"}, {"not_measured", o.chain.scale_skip_reason}};
  }
  return j;
}

json OutputJson(const PreprocessOutcome& o) {
  json j;
  j["points"] = o.chain.output_points;
  j["artifact"] = o.artifact_name;
  j["media_type"] = o.media_type;
  j["sha256"] = o.sha256;
  j["size_bytes"] = o.size;
  j["dataset_id"] = o.dataset_id;
  j["dataset_name"] = o.dataset_name;
  j["has_normals"] = o.has_normals;
  if (!o.bounds.empty()) j["bounds"] = {{"min", Vec(o.bounds.min)}, {"max", Vec(o.bounds.max)}};
  return j;
}

}  // namespace

std::string PreprocessReportJson(const PreprocessOutcome& o) {
  json j;
  j["job_id"] = o.job_id;
  j["input"] = InputJson(o);
  j["parameters"] = ParametersJson(o);
  j["steps"] = StepsJson(o);
  j["results"] = ResultsJson(o);
  j["origin"] = Vec(o.origin);
  j["crs"] = o.crs;
  j["output"] = OutputJson(o);
  double total = o.read_seconds + o.write_seconds + o.inspect_seconds;
  for (const PreprocessStep& s : o.chain.steps) total += s.seconds;
  j["seconds_total"] = total;
  return j.dump(2) + "\n";
}

}  // namespace asbuilt::handlers
