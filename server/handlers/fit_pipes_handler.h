// The fit_pipes job (issue 4): pipes from seed picks, one seed group per
// pipe. Prepares the cloud once per dataset (fitting_preparation.h), fits
// every pick (recognition, Gauss-map axis, section circle), joins the picks
// of a group into one pipe refined over its inliers, snaps the radius to the
// catalog (the default one, or a site catalog given as params.site_catalog),
// trims it into segments, and writes report.json, pipes.step, pipes.ifc and
// inliers.ply. A pick that is not on a pipe gives a verdict with the reason
// instead of a cylinder.
//
// Automatic mode (no seeds): every cylinder in the cloud
// (automatic_pipes.h), reported, snapped and trimmed the same way.
#pragma once

#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class FitPipesHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "fit_pipes"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
