// Bundle adjustment of a COLMAP model with GPS position priors on the
// camera centres (Ceres): what COLMAP 3.12's pose_prior_mapper adds to the
// mapper, applied after the model is aligned to the ENU frame (COLMAP 3.8
// has no pose-prior mapper). The priors pull a drifting or bent
// reconstruction back onto the flight the GPS recorded, and fix the gauge
// (scale included), so the result is metric without a separate similarity.
//
// Residuals: reprojection (Huber, in pixels) of every observation, and
// (C - gps) / sigma per axis for every image with a prior. Poses, points,
// focal lengths and distortion are refined; principal points stay fixed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/colmap_model.h"

namespace asbuilt::reconstruction {

struct PositionPrior {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ENU, m
  double horizontal_sigma_m = 0.02;
  double vertical_sigma_m = 0.03;
};

struct PosePriorOptions {
  double huber_px = 1.0;      // reprojection loss scale
  int max_iterations = 100;
  int threads = 1;
  bool refine_intrinsics = true;
};

struct PosePriorSummary {
  double initial_reprojection_rms_px = 0.0;
  double final_reprojection_rms_px = 0.0;
  double initial_prior_rms_m = 0.0;  // |C - gps| over the images with a prior
  double final_prior_rms_m = 0.0;
  int iterations = 0;
  size_t observations = 0;
  size_t priors = 0;
};

// Priors are keyed by image id. kInvalidArgument for fewer than 3 priors
// (they must fix the gauge), a non-positive or non-finite sigma, or a
// camera model the projection does not handle; kDegenerate when the solver
// fails; kCancelled between iterations when progress says so. The model's
// point errors are updated to the refined reprojection errors.
Result<PosePriorSummary> AdjustWithPositionPriors(ColmapModel& model, const std::map<uint32_t, PositionPrior>& priors,
                                                  const PosePriorOptions& options, const Progress& progress = {});

// RMS reprojection error over every observation of the model's points, px.
double ReprojectionRms(const ColmapModel& model);

}  // namespace asbuilt::reconstruction
