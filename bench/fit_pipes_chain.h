// The fit_pipes job's chain (server/handlers/fitting_preparation.cpp and
// fit_pipes_handler.cpp) on an in-memory cloud, with each stage timed, for
// the pick benchmarks: the same calls with the job's default parameters,
// minus the file reading, the preparation cache and the job outputs.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/fitting/catalog_snap.h"
#include "core/fitting/multi_pick_pipe.h"
#include "core/fitting/pick_fit.h"
#include "core/fitting/pipe_trimming.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt::bench {

struct PreparedSite {
  PointCloud cloud;                            // deduplicated, normals, curvature, labels = region
  std::unique_ptr<KdTree> tree;                // on cloud.positions()
  CloudScale scale;
  std::vector<std::vector<uint32_t>> regions;  // point indices per region label
  size_t duplicates_removed = 0;
  // Seconds per stage.
  double duplicates_s = 0, surfaces_s = 0, tree_s = 0, scale_s = 0;
  double total_s() const { return duplicates_s + surfaces_s + tree_s + scale_s; }
};

// FindNearDuplicates, PrepareSurfaces (k 30, smoothness 3 deg, curvature
// threshold from the noise, min region 50: FittingPreparationOptions'
// defaults), KdTree, EstimateCloudScale. The input is released once
// deduplicated, as in the job. Exits with a message on failure.
PreparedSite PrepareLikeFitPipes(PointCloud input, int threads);

// What the job does with one seed group after preparation.
struct ObjectFit {
  FitVerdict verdict;                 // the object's verdict, as report.json gives it
  std::vector<PickSection> sections;  // the confident-or-flagged picks' sections
  std::vector<uint32_t> region;       // the points the fit grew over (the picked region)
  bool has_fit = false;
  CylinderFit fit;
  SnapResult snap;
  std::vector<TrimmedSegment> segments;
  double picks_s = 0, multi_s = 0, snap_s = 0, trim_s = 0;
  double total_s() const { return picks_s + multi_s + snap_s + trim_s; }
};

// FitPick per pick (local coordinates) -> FitMultiPickPipe grown along the
// axis through the tree -> SnapToCatalog -> TrimCylinder, with the job's
// default parameters. Exits with a message on an error (not a verdict).
ObjectFit FitObjectLikeFitPipes(const PreparedSite& site, std::span<const Eigen::Vector3d> picks);

// The job's last step over all objects (fit_pipes_handler.cpp
// PreferSiteStandard, default snapping only): the standard most snapped
// pipes snap to is taken as the site's, and every other pipe with a size of
// it within tolerance is snapped there. `snaps` are the confident pipes'.
void PreferMajorityStandard(std::span<SnapResult* const> snaps);


}  // namespace asbuilt::bench
