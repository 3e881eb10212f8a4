// Step 3 of the pick method: the normal plane and the Gauss-map axis.
//
// The band is the set of points within band_width / 2 of the plane through
// `origin` normal to the axis (and within radius_bound of origin, and, when
// a section circle is known, near that circle). On a cylinder every surface
// normal is perpendicular to the axis, so the axis is the eigenvector of
// the smallest eigenvalue of sum w_i n_i n_i^T over the band's normals (the
// paper's Gauss-map refinement, 3.4.1). Weights are Cauchy on n_i . axis so
// normals of outliers and of neighbouring objects count little. The band
// is re-selected with the new plane until the axis turns less than the
// tolerance.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

struct AxisRefinementOptions {
  double band_width = 0.0;     // m, full slab width (> 0)
  double radius_bound = 0.0;   // m, band points within this of origin (> 0)
  int max_iterations = 20;
  double convergence_deg = 0.01;
  double normal_radius = 0.0;  // m, for normals estimated here (cloud without normals); > 0 then
  // Known section (after a circle fit): keep only points whose distance to
  // the axis is within annulus_tolerance of annulus_radius.
  double annulus_radius = 0.0;
  double annulus_tolerance = 0.0;
  double normal_scale = 0.1;   // Cauchy scale of n . axis (~6 degrees)
};

struct AxisRefinement {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  std::vector<uint32_t> band;  // the band of the last iteration
  int iterations = 0;
  bool converged = false;
  double last_turn_deg = 0.0;  // how far the last iteration turned the axis
  double eigen_ratio = 0.0;    // smallest / middle eigenvalue: ~0 on a cylinder
};

// Normals: `normals` (the cloud's, same size as tree.points()) or, when
// empty, quadric normals over options.normal_radius for the band points.
// Errors: kInvalidArgument (non-finite input, non-positive widths),
// kDegenerate (fewer than 6 band points with normals), kCancelled.
Result<AxisRefinement> RefineAxis(const KdTree& tree, std::span<const Eigen::Vector3f> normals,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& initial_axis,
                                  const AxisRefinementOptions& options, const Progress& progress = {});

}  // namespace asbuilt
