// The whole measurement of one precast component (issue 5, steps 1-5):
// dual-seed extraction from a site cloud, multi-plane segmentation, the
// measurement tree and its dimensions with uncertainties. The component is
// worked on in a local frame of its own (origin at its centre), so a
// georeferenced site keeps its precision; report global positions with
// tree.Global().
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/measurement/dimensions.h"
#include "core/measurement/measurement_tree.h"
#include "core/measurement/plane_segmentation.h"
#include "core/measurement/tree_builder.h"
#include "core/segmentation/dual_seed_extraction.h"

namespace asbuilt {

struct MeasureOptions {
  DualSeedOptions extraction;
  PlaneSegmentationOptions planes;
  TreeOptions tree;
  double parallel_tolerance_deg = 2.0;  // face distances; (0, 45]
  int threads = 0;
};

struct ComponentMeasurement {
  std::optional<DualSeedResult> extraction;  // when measured from a site cloud with seeds
  PointCloud component;                      // its points (own origin), normals and curvature filled
  PlaneSegmentation segmentation;            // labels index component's points
  MeasurementTree tree;
  std::vector<Dimension> dimensions;
  std::optional<PlaneFit> ground;            // component's local frame
};

Status ValidateMeasureOptions(const MeasureOptions& options);

// From a site cloud and the two seeds (global coordinates). Errors: those
// of ExtractComponent, then MeasureComponentCloud's.
Result<ComponentMeasurement> MeasureComponent(const PointCloud& site, const Eigen::Vector3d& ground_seed,
                                              const Eigen::Vector3d& component_seed, const MeasureOptions& options,
                                              const Progress& progress = {});

// From the component's points alone; `ground_global` (n . X + d = 0 in
// global coordinates, normal up) gives the overall height. Errors:
// kInvalidData for no points or non-finite ones, kDegenerate for fewer than
// 20 points, no plane of min_plane_points, or a single plane (nothing to
// measure between faces); kInvalidArgument for bad options; kCancelled.
// Two parallel planes, or faces that do not close, give a partial tree
// (tree.partial() with the reasons).
Result<ComponentMeasurement> MeasureComponentCloud(PointCloud component, const std::optional<PlaneFit>& ground_global,
                                                   const MeasureOptions& options, const Progress& progress = {});

// A plane moved from the frame with origin `from` to the one with origin `to`.
PlaneFit PlaneInFrame(const PlaneFit& plane, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace asbuilt
