// The per-pick pipeline (steps 2-4 of issue 4's method): recognise the
// pick's neighbourhood (local quadric curvature and its stability), refine
// the axis with the Gauss map of the neighbour band, fit the section circle
// (Kasa start, Ceres LM with Cauchy loss), then re-band around the found
// circle and repeat, so outliers and neighbouring objects leave the band.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/fit_verdict.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

// The per-pick fields of FitPipesParams (proto/asbuilt/v1/job_params.proto);
// 0 means the derived default, as there.
struct PickFitParams {
  double neighborhood_radius = 0.0;  // m; 0 = multi-scale from max(4 spacings, 3 noise)
  double band_width = 0.0;           // m; 0 = the curvature radius, at least 6 spacings, at most 0.3 m
  int max_axis_iterations = 0;       // 0 = 20; range 1..1000
  double axis_convergence_deg = 0.0; // 0 = 0.01; range (0, 10]
  double robust_loss_scale = 0.0;    // m; 0 = 3 x the measured noise (at least 0.3 spacing)
  int rounds = 3;                    // band -> axis -> circle rounds (>= 1)
};

struct PickFit {
  FitVerdict verdict;                   // confident, refused or flagged (with the reason)
  SurfaceKind kind = SurfaceKind::kOther;
  bool has_cylinder = false;            // false when refused
  Cylinder cylinder;                    // point = the section centre (local coordinates)
  std::vector<uint32_t> band;           // inliers of the final section circle
  double rms = 0.0;                     // of the band around the circle (m)
  int axis_iterations = 0;              // Gauss-map iterations, all rounds
  int circle_iterations = 0;            // Ceres iterations, all rounds
  double curvature_radius = 0.0;        // 1 / |k1| of the local surface (m), 0 if planar
  double neighborhood_radius = 0.0;     // the local surface's radius used
  double band_width = 0.0;              // used
};

// `tree` must be built on cloud.positions(); `scale` measured on the cloud
// (EstimateCloudScale, once per dataset). Uses cloud.normals() when present,
// else estimates quadric normals for the band. A refusal is a PickFit with
// verdict.refused(), not an error. Errors: kInvalidData (empty cloud, tree
// of another size), kInvalidArgument (non-finite pick or scale, absurd
// params, naming the field), kCancelled.
Result<PickFit> FitPick(const PointCloud& cloud, const KdTree& tree, const CloudScale& scale,
                        const Eigen::Vector3d& pick, const PickFitParams& params = {},
                        const Progress& progress = {});

// Same, measuring the scale first (EstimateCloudScale: tens of ms on big clouds).
Result<PickFit> FitPick(const PointCloud& cloud, const KdTree& tree, const Eigen::Vector3d& pick,
                        const PickFitParams& params = {}, const Progress& progress = {});

}  // namespace asbuilt
