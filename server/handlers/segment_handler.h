// The segment job (issue 5, step 6): region growing (PCA normals, k and
// smoothness as given, seeds by curvature) with a least-squares plane per
// region, or DBSCAN clusters; with the two dual seeds (a GROUND and a
// COMPONENT seed group) the ground is removed first and only the
// component's cluster is segmented. Writes labelled.ply (the segmented
// points, label = segment id, -1 = none, coloured by segment) and
// segments.json (segment_report.h; schema in docs/jobs-segment.md).
#pragma once

#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class SegmentHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "segment"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
