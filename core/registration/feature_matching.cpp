#include "core/registration/feature_matching.h"

#include <nanoflann.hpp>

#include <random>

namespace asbuilt::registration {

namespace {

// nanoflann adaptor over a span of 33-bin histograms.
struct FeatureSet {
  std::span<const FpfhFeature> features;
  size_t kdtree_get_point_count() const { return features.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return features[i][dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const { return false; }
};

using FeatureTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FeatureSet>, FeatureSet,
                                                        33, uint32_t>;

// Index in `tree` of the nearest feature to each of `queries`.
bool NearestAll(const FeatureTree& tree, std::span<const FpfhFeature> queries, std::vector<uint32_t>& nearest,
                const Progress& progress, double begin, double end) {
  nearest.resize(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    uint32_t index = 0;
    float sq = 0.0f;
    nanoflann::KNNResultSet<float, uint32_t> result(1);
    result.init(&index, &sq);
    tree.findNeighbors(result, queries[i].data(), nanoflann::SearchParams());
    nearest[i] = index;
    if (i % 2048 == 0 && !progress.Update("registration: matching", begin + (end - begin) * i / queries.size())) {
      return false;
    }
  }
  return true;
}

}  // namespace

Result<std::vector<Correspondence>> MutualFeatureMatches(std::span<const FpfhFeature> source,
                                                         std::span<const FpfhFeature> target,
                                                         const Progress& progress) {
  if (source.empty() || target.empty()) {
    return MakeError(ErrorCode::kInvalidData, "feature matching needs features on both clouds");
  }
  const FeatureSet source_set{source};
  const FeatureSet target_set{target};
  FeatureTree source_tree(33, source_set, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  FeatureTree target_tree(33, target_set, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  source_tree.buildIndex();
  target_tree.buildIndex();
  std::vector<uint32_t> source_to_target, target_to_source;
  if (!NearestAll(target_tree, source, source_to_target, progress, 0.0, 0.5) ||
      !NearestAll(source_tree, target, target_to_source, progress, 0.5, 1.0)) {
    return MakeError(ErrorCode::kCancelled, "registration cancelled while matching features");
  }
  std::vector<Correspondence> mutual;
  for (uint32_t i = 0; i < source_to_target.size(); ++i) {
    const uint32_t j = source_to_target[i];
    if (target_to_source[j] == i) mutual.push_back({i, j});
  }
  return mutual;
}

std::vector<Correspondence> TupleTest(std::span<const Correspondence> matches,
                                      std::span<const Eigen::Vector3d> source_points,
                                      std::span<const Eigen::Vector3d> target_points, const TupleOptions& options) {
  std::vector<Correspondence> accepted;
  if (matches.size() < 3) return accepted;
  std::mt19937_64 rng(options.seed);  // fully specified by the standard: same triples everywhere
  const size_t trials = options.trials_per_correspondence * matches.size();
  const auto edge_agrees = [&](const Correspondence& a, const Correspondence& b) {
    const double ds = (source_points[a.source] - source_points[b.source]).norm();
    const double dt = (target_points[a.target] - target_points[b.target]).norm();
    return ds * options.scale < dt && dt < ds / options.scale;
  };
  size_t tuples = 0;
  for (size_t t = 0; t < trials && tuples < options.max_tuples; ++t) {
    const Correspondence& a = matches[rng() % matches.size()];
    const Correspondence& b = matches[rng() % matches.size()];
    const Correspondence& c = matches[rng() % matches.size()];
    if (edge_agrees(a, b) && edge_agrees(b, c) && edge_agrees(c, a)) {
      accepted.push_back(a);
      accepted.push_back(b);
      accepted.push_back(c);
      ++tuples;
    }
  }
  return accepted;
}

}  // namespace asbuilt::registration
