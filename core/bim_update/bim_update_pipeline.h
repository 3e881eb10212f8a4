// The bim_update job's method from end to end (issue 7; the paper's
// framework): read the design IFC, preprocess the scan (non-finite points
// dropped, voxel grid 10 mm, statistical outliers k = 20 / 2 sigma),
// register it to the design's structure (FPFH + FGR or RANSAC, then
// point-to-plane ICP), move it into the design's frame, find its pipes,
// ducts and fittings with per-point classes, match them to the design,
// correct them with the design's fitting dimensions, judge every
// component, and write the updated IFC. The job handler adds the files.
#pragma once

#include <string>

#include "core/bim/step21_file.h"
#include "core/bim_scan/mep_extraction.h"
#include "core/bim_update/bim_update_result.h"
#include "core/bim_update/component_matching.h"
#include "core/bim_update/component_verdicts.h"
#include "core/bim_update/design_prior_correction.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/registration/scan_registration.h"

namespace asbuilt::bim {

struct BimUpdateOptions {
  double voxel_size = 0.01;     // m; 0 = no voxel grid
  bool remove_outliers = true;
  int outlier_k = 20;
  double outlier_std_ratio = 2.0;
  registration::RegistrationOptions registration;
  bim_scan::MepExtractionOptions extraction;
  MatchOptions match;
  CorrectionOptions correction;
  VerdictOptions verdict;
  std::string design_name = "design.ifc";  // for messages and the report
  int threads = 0;
};

// Errors name the stage: the design (the reader names design_file's name), registration
// (e.g. "scan does not overlap the design"), extraction, or the writer.
// The scan is taken by value: it is preprocessed and moved in place.
Result<BimUpdateResult> RunBimUpdate(PointCloud scan, const Step21File& design_file,
                                     const BimUpdateOptions& options, const Progress& progress = {});

}  // namespace asbuilt::bim
