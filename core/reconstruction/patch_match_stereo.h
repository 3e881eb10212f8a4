// Depth and normal map of one reference view by PatchMatch stereo (Bleyer
// et al. 2011; the red-black scheme of Galliani et al.'s Gipuma, 2015):
// every pixel holds a plane (depth, normal); planes are initialised at
// random, propagated from neighbours of the other checkerboard colour and
// refined by shrinking random perturbations. A plane is scored by the
// normalised cross-correlation of the reference window with its homography
// into each source view; the cost of a pixel is the mean of its best half
// of the source views' (1 - NCC), so an occluded view does not veto a
// surface the others agree on. Rows of one colour are processed in
// parallel (core/common/parallel_for.h); each pixel's random numbers depend
// only on its position and the iteration, so the result does not depend on
// the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/stereo_view.h"

namespace asbuilt::reconstruction {

struct PatchMatchOptions {
  int window_radius = 5;   // px, NCC window half-size
  int window_step = 2;     // px between the window's samples (the window keeps its extent)
  int iterations = 4;      // red + black passes each
  double min_ncc = 0.3;    // pixels scoring worse are invalid
  double min_texture = 0.01;  // grey standard deviation in the window below which a pixel is not matched
  int threads = 0;         // 0 = all cores
  uint64_t seed = 1;
};

struct DepthMap {
  int width = 0;
  int height = 0;
  std::vector<float> depth;             // camera z, 0 = invalid
  std::vector<Eigen::Vector3f> normal;  // camera frame, unit, facing the camera
  std::vector<float> cost;              // 1 - NCC aggregated, in [0, 2]
  bool Valid(size_t i) const { return depth[i] > 0.0f; }
  size_t ValidCount() const;
};

// kInvalidArgument for no source view, an absurd option, or a depth range
// that is not 0 < min < max; kCancelled when progress says so.
Result<DepthMap> ComputeDepthMap(const StereoView& reference, const std::vector<const StereoView*>& sources,
                                 double min_depth, double max_depth, const PatchMatchOptions& options,
                                 const Progress& progress = {});

}  // namespace asbuilt::reconstruction
