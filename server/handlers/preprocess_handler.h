// The "preprocess" job: one point cloud input (a dataset or another job's
// artifact) -> the cleaned cloud as artifact cloud.<ply|las|pcd>, a
// report.json, and a new point-cloud dataset registered from the cloud with
// its provenance. Steps, parameters and report fields: docs/jobs-preprocess.md.
//
// Progress stages, in order: "read", then the enabled chain steps
// ("finite", "duplicates", "voxel", "outliers", "sort", "normals",
// "measure"), "write", "register"; the fraction covers the whole job and
// never goes back. A cancel seen before "register" leaves nothing listed;
// once the artifacts are being stored the job finishes.
#pragma once

#include <string_view>

#include "core/common/error.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class PreprocessHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "preprocess"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
