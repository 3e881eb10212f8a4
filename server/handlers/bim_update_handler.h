// The bim_update job (issue 7): the as-designed IFC (params.design) and the
// scan of the installed MEP (inputs[0]) -> the updated IFC, report.json,
// deviation.png and classes.ply (the scan in the design's frame, a class
// label per point). The method is core/bim_update/bim_update_pipeline.h;
// the artifacts are described in docs/api-bim-update.md.
#pragma once

#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class BimUpdateHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "bim_update"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
