// report.json of a preprocess job: what went in, each step's point counts
// and time, the parameters actually used (derived defaults resolved), the
// measured spacing and noise, and what came out. Fields: docs/jobs-preprocess.md.
#pragma once

#include <cstdint>
#include <string>

#include "core/cloud/point_cloud.h"
#include "core/geometry/preprocess_pipeline.h"
#include "core/io/base/read_options.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/preprocess_plan.h"

namespace asbuilt::handlers {

struct PreprocessOutcome {
  std::string job_id;
  ResolvedInput input;
  io::ReadReport read;
  double read_seconds = 0.0;
  PreprocessPlan plan;
  PreprocessReport chain;
  // The output cloud's frame.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::string crs;
  Bounds3d bounds;
  bool has_normals = false;
  // The written cloud and the dataset registered from it.
  std::string artifact_name;
  std::string media_type;
  std::string sha256;
  uint64_t size = 0;
  double write_seconds = 0.0;
  double inspect_seconds = 0.0;
  std::string dataset_id;
  std::string dataset_name;
};

std::string PreprocessReportJson(const PreprocessOutcome& outcome);

}  // namespace asbuilt::handlers
