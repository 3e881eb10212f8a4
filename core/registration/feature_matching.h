// Correspondences between two feature clouds for Fast Global Registration
// (Zhou, Park, Koltun 2016, section 3): nearest neighbours in FPFH space in
// both directions, the mutual ones kept (the reciprocity test), then the
// tuple test: random triples whose pairwise distances agree in both clouds
// within a ratio tau.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/registration/fpfh_features.h"

namespace asbuilt::registration {

struct Correspondence {
  uint32_t source = 0;
  uint32_t target = 0;
};

// Mutual nearest neighbours in feature space (both sets non-empty).
// kCancelled when progress asks to stop.
Result<std::vector<Correspondence>> MutualFeatureMatches(std::span<const FpfhFeature> source,
                                                         std::span<const FpfhFeature> target,
                                                         const Progress& progress = {});

struct TupleOptions {
  double scale = 0.95;      // tau: a triple passes when every edge ratio lies in [tau, 1/tau]
  size_t max_tuples = 1000; // stop after this many accepted triples
  size_t trials_per_correspondence = 100;
  uint64_t seed = 1;
};

// The correspondences of accepted triples (a correspondence may repeat, as
// in the paper's implementation: it then weighs more).
std::vector<Correspondence> TupleTest(std::span<const Correspondence> matches,
                                      std::span<const Eigen::Vector3d> source_points,
                                      std::span<const Eigen::Vector3d> target_points, const TupleOptions& options);

}  // namespace asbuilt::registration
