// The measure job (issue 5): a precast component's dimensions from a site
// cloud and two seeds (a GROUND and a COMPONENT seed group, one point
// each). Dual-seed extraction, multi-plane segmentation, the measurement
// tree, dimensions with uncertainties and, with params.design (a JSON of
// nominal dimensions), deviations and pass/fail against the tolerance table
// (params.tolerances, or PCI MNL-135-00's). Writes the artifacts of
// measure_outputs.h. Without seeds the whole input is taken as the
// component (a cloud already cut out).
#pragma once

#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

class MeasureHandler final : public jobs::JobHandler {
 public:
  std::string_view type() const override { return "measure"; }
  Status Run(jobs::JobContext& context) override;
};

}  // namespace asbuilt::handlers
