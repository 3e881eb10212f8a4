// Geotagged photos -> a sparse model in metres on the ENU frame: COLMAP
// extraction, matching and mapping (colmap_runner.h), model_aligner onto
// the GPS camera positions (the similarity's scale is the paper's global
// scaling factor), then the bundle adjustment with GPS position priors
// (pose_prior_adjustment.h). Without enough GPS the model stays in COLMAP's
// arbitrary units and the result says the scale is unknown.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/colmap_model.h"
#include "core/reconstruction/colmap_runner.h"
#include "core/reconstruction/image_geotags.h"
#include "core/reconstruction/pose_prior_adjustment.h"

namespace asbuilt::reconstruction {

struct SparseOptions {
  ColmapSettings colmap;        // colmap.matcher is used unless auto_matcher
  bool auto_matcher = true;     // exhaustive up to exhaustive_max_images (or without GPS), else spatial
  size_t exhaustive_max_images = 50;
  bool position_priors = true;  // the adjustment with GPS priors after the alignment
  double alignment_max_error_m = 0.0;  // 0 = 3 x the median horizontal GPS sigma
  PosePriorOptions prior_adjustment;
};

struct ImageResult {
  std::string name;            // the file name
  std::string colmap_name;     // "<camera folder>/<file name>"
  bool registered = false;
  uint32_t image_id = 0;       // in the model, when registered
  bool has_gps = false;
  Eigen::Vector3d gps_enu = Eigen::Vector3d::Zero();
  // |centre - GPS| after the alignment, and after the prior adjustment
  // (NaN when not registered or without GPS).
  double aligned_residual_m = std::numeric_limits<double>::quiet_NaN();
  double final_residual_m = std::numeric_limits<double>::quiet_NaN();
  // The camera centre right after the GPS alignment (before the prior
  // adjustment), ENU; NaN when not registered or not georeferenced.
  Eigen::Vector3d aligned_centre = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct SparseResult {
  ColmapModel model;              // ENU metres when georeferenced
  bool georeferenced = false;
  double scale_factor = 0.0;      // metres per COLMAP unit (0 when not georeferenced)
  double alignment_rms_m = 0.0;   // camera centres vs GPS after model_aligner
  double final_rms_m = 0.0;       // after the prior adjustment (= alignment_rms_m without it)
  double alignment_max_error_m = 0.0;
  size_t alignment_inliers = 0;   // images within alignment_max_error_m after the alignment
  std::optional<PosePriorSummary> priors;
  MatcherKind matcher = MatcherKind::kExhaustive;
  std::vector<ImageResult> images;  // in the geotag order
  std::vector<StageTime> times;
  std::vector<std::string> notes;   // what the report should warn about
  size_t registered() const;
};

// `workspace` is an empty or missing folder the run may fill (COLMAP's
// database, image links, models, logs). Errors: kInvalidArgument for fewer
// than 2 images; kFailedPrecondition when COLMAP is missing or fails,
// naming the stage and COLMAP's reason, or a spatial matcher without GPS;
// kDegenerate when the images do not overlap (no model); kCancelled.
Result<SparseResult> ReconstructSparse(const GeotagSet& geotags, const std::filesystem::path& workspace,
                                       const SparseOptions& options, const Progress& progress = {});

}  // namespace asbuilt::reconstruction
