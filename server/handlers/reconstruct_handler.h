// The reconstruct job (issue 6): an image set (a tar, tar.gz or zip of
// geotagged photos) -> a metric, georeferenced dense cloud. Extracts the
// JPEG photos into the job's workspace, runs the core pipeline
// (core/reconstruction/reconstruction_pipeline.h: EXIF GPS -> ENU, COLMAP
// SfM, GPS alignment with its scale factor, bundle adjustment with GPS
// priors, multi-view stereo) with progress per stage, and writes dense.ply,
// sparse.ply, cameras.json and report.json (reconstruct_outputs.h). The
// dense cloud is also registered as a point-cloud dataset.
//
// Specific errors: a set of one photo (kInvalidArgument), photos that do
// not overlap (kDegenerate), a corrupt JPEG (kInvalidData naming the
// member), no EXIF on any photo (kFailedPrecondition, unless gps.ignore_gps
// accepts an unknown scale), COLMAP missing (kFailedPrecondition).
#pragma once

#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class ReconstructHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "reconstruct"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
