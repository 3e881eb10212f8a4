#include "core/segmentation/neighbor_lists.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "core/common/parallel_for.h"
#include "core/segmentation/spatial_blocks.h"

namespace asbuilt {

namespace {

// Points a block: a block's candidate set grows with its extent, the cost
// of its two tree searches is shared by its points.
constexpr size_t kBlockPoints = 32;
// Relative slack on radii so float rounding never drops a true neighbour.
constexpr float kSlack = 1e-4f;
// nanoflann's radius search keeps distances below the radius, not equal:
// a block of coincident points (r_c = extent = 0) needs a positive one.
constexpr float kMinRadius = 1e-18f;
// Rings around a block's centre that candidates are sorted into.
constexpr size_t kRings = 16;
// Floats a SIMD register holds (SSE2, part of every x86-64).
constexpr size_t kLanes = 4;

// (squared distance, candidate slot) as one integer: non-negative floats
// order as their bits do, so keys order by distance, then slot, and are
// distinct.
uint64_t Key(float sq_distance, uint32_t slot) {
  uint32_t bits;
  std::memcpy(&bits, &sq_distance, sizeof bits);
  return uint64_t{bits} << 32 | slot;
}
uint32_t DistanceBits(uint64_t key) { return static_cast<uint32_t>(key >> 32); }
uint32_t Slot(uint64_t key) { return static_cast<uint32_t>(key); }

// The k-th smallest (1-based) of the n distinct keys in `work` (n >= k >= 1;
// `work` is overwritten, `spare` is scratch of n entries) by quickselect
// with branch-free partitions: the comparisons are unpredictable, so
// branches would cost more than the arithmetic.
uint64_t KthSmallest(uint64_t* work, uint64_t* spare, size_t n, size_t k) {
  for (;;) {
    if (n == 1) return work[0];
    const uint64_t a = work[0], b = work[n / 2], c = work[n - 1];
    const uint64_t pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));  // median of three
    // Smaller keys fill spare from the front, larger from the back; each
    // key is written to both ends and kept by one (the pivot by none).
    size_t below = 0, above = 0;
    for (size_t j = 0; j < n; ++j) {
      const uint64_t x = work[j];
      spare[below] = x;
      spare[n - 1 - above] = x;
      below += x < pivot;
      above += x > pivot;
    }
    if (k == below + 1) return pivot;
    uint64_t* next = work;
    if (k <= below) {
      work = spare;
      n = below;
    } else {
      work = spare + (n - above);
      k -= below + 1;
      n = above;
    }
    spare = next;
  }
}

// Per-thread buffers, reused from block to block.
struct Scratch {
  std::vector<uint32_t> idx;    // the block's candidates (point indices)
  std::vector<float> d2;        // tree search output
  std::vector<float> x, y, z;   // candidate positions, one array a coordinate, padded to kLanes
  std::vector<float> dist;      // squared distances to the current point
  std::vector<uint64_t> inner_bits, between_bits;  // candidate j is bit j % 64 of word j / 64
  std::vector<float> between_dist;                 // the candidates between the bounds:
  std::vector<uint32_t> between_slot;              // distances and slots
  std::vector<uint64_t> work, spare;  // selection scratch
  std::vector<uint32_t> chosen;
  std::vector<std::pair<uint32_t, uint32_t>> ties;  // (rank, index)
  float previous_centre_kth = 0.0f;  // of the thread's previous block; 0 = none yet
  std::vector<uint8_t> ring;
  std::vector<uint32_t> sorted_idx;
  std::array<uint32_t, kRings> ring_end{};
  std::vector<float> done_x, done_y, done_z, done_kth;  // the block's points done, and their k-th distances
};

// Squared distances from p to candidates [0, m) (rounded up to kLanes; the
// padding is infinitely far) as nanoflann's L2_Simple_Adaptor computes them,
// and bit masks of those below inner_sq and of those in [inner_sq, bound_sq].
void DistancesAndMasks(const Eigen::Vector3f& p, float inner_sq, float bound_sq, size_t m, Scratch& s) {
  const size_t words = (m + 63) / 64;
  s.inner_bits.assign(words, 0);
  s.between_bits.assign(words, 0);
#ifdef __SSE2__
  const __m128 px = _mm_set1_ps(p.x()), py = _mm_set1_ps(p.y()), pz = _mm_set1_ps(p.z());
  const __m128 inner = _mm_set1_ps(inner_sq), bound = _mm_set1_ps(bound_sq);
  for (size_t j = 0; j < m; j += kLanes) {
    const __m128 dx = _mm_sub_ps(px, _mm_loadu_ps(&s.x[j]));
    const __m128 dy = _mm_sub_ps(py, _mm_loadu_ps(&s.y[j]));
    const __m128 dz = _mm_sub_ps(pz, _mm_loadu_ps(&s.z[j]));
    const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    _mm_storeu_ps(&s.dist[j], d);
    const auto in = static_cast<uint64_t>(_mm_movemask_ps(_mm_cmplt_ps(d, inner)));
    const auto between =
        static_cast<uint64_t>(_mm_movemask_ps(_mm_and_ps(_mm_cmpge_ps(d, inner), _mm_cmple_ps(d, bound))));
    s.inner_bits[j / 64] |= in << (j % 64);
    s.between_bits[j / 64] |= between << (j % 64);
  }
#else
  for (size_t j = 0; j < m; ++j) {
    const float dx = p.x() - s.x[j], dy = p.y() - s.y[j], dz = p.z() - s.z[j];
    const float d = dx * dx + dy * dy + dz * dz;
    s.dist[j] = d;
    s.inner_bits[j / 64] |= uint64_t{d < inner_sq} << (j % 64);
    s.between_bits[j / 64] |= uint64_t{d >= inner_sq && d <= bound_sq} << (j % 64);
  }
#endif
}

// Scanner grids give exact float ties at the k-th distance. Which of the
// tied candidates make the list must not depend on the order of the points
// or of the tree search: those of lowest rank (index when no ranks) do.
// Redoes the choice of the `need` nearest among the `between` candidates
// into s.chosen[first, first + need) when the k-th distance is tied.
void ResolveTiesByRank(std::span<const uint32_t> rank, float kth, size_t between, size_t first, size_t need,
                       Scratch& s) {
  size_t chosen = first;
  s.ties.clear();
  for (size_t j = 0; j < between; ++j) {
    const uint32_t index = s.idx[s.between_slot[j]];
    if (s.between_dist[j] < kth) {
      s.chosen[chosen++] = index;
    } else if (s.between_dist[j] == kth) {
      s.ties.push_back({rank.empty() ? index : rank[index], index});
    }
  }
  std::sort(s.ties.begin(), s.ties.end());
  for (size_t t = 0; chosen < first + need; ++t) s.chosen[chosen++] = s.ties[t].second;
}

// The k nearest of one point p among the block's first m candidates, into
// s.chosen[0, k), given bounds on p's k-th distance r_p: inner < r_p <=
// bound. Candidates nearer than `inner` are in the list without a
// comparison; the rest is chosen among those up to `bound`. Returns false
// when the bounds do not hold (float rounding beyond the slack: the caller
// then asks the tree).
bool SelectNearest(const Eigen::Vector3f& p, float inner_sq, float bound_sq, size_t k, size_t m,
                   std::span<const uint32_t> rank, Scratch& s, float& kth_sq) {
  DistancesAndMasks(p, inner_sq, bound_sq, m, s);
  size_t inner = 0, between = 0;
  for (size_t w = 0; w < s.inner_bits.size(); ++w) {
    for (uint64_t bits = s.inner_bits[w]; bits != 0; bits &= bits - 1) {
      s.chosen[inner++] = s.idx[w * 64 + static_cast<size_t>(std::countr_zero(bits))];
    }
    for (uint64_t bits = s.between_bits[w]; bits != 0; bits &= bits - 1) {
      const size_t j = w * 64 + static_cast<size_t>(std::countr_zero(bits));
      s.between_dist[between] = s.dist[j];
      s.between_slot[between++] = static_cast<uint32_t>(j);
    }
  }
  if (inner >= k || inner + between < k) return false;
  const size_t need = k - inner;
  for (size_t j = 0; j < between; ++j) s.work[j] = Key(s.between_dist[j], s.between_slot[j]);
  const uint64_t kth_key = KthSmallest(s.work.data(), s.spare.data(), between, need);
  const uint32_t kth_bits = DistanceBits(kth_key), kth_slot = Slot(kth_key);
  std::memcpy(&kth_sq, &kth_bits, sizeof kth_sq);
  size_t chosen = inner;
  bool tie_left_out = false;
  for (size_t j = 0; j < between; ++j) {  // keys up to the k-th: (distance, slot) <= kth's
    const float d = s.between_dist[j];
    const bool tied = d == kth_sq;
    s.chosen[chosen] = s.idx[s.between_slot[j]];
    chosen += (d < kth_sq) | (tied & (s.between_slot[j] <= kth_slot));
    tie_left_out |= tied & (s.between_slot[j] > kth_slot);
  }
  if (tie_left_out) ResolveTiesByRank(rank, kth_sq, between, inner, need, s);
  return true;
}

// Orders the candidates s.idx (distances to the centre s.d2) by ring of
// width radius / kRings around the centre (stable: search order within a
// ring) into s.idx and s.x/y/z; s.ring_end[r] = end of ring r. A block
// point p then only looks at the rings within |p - c| + r_p, about half.
void SortIntoRings(std::span<const Eigen::Vector3f> points, float ring_scale, Scratch& s) {
  const size_t m = s.idx.size();
  s.ring.resize(m);
  std::array<uint32_t, kRings + 1> start{};
  for (size_t j = 0; j < m; ++j) {
    const float reach = std::sqrt(s.d2[j]) * ring_scale;
    s.ring[j] = static_cast<uint8_t>(std::min(reach, static_cast<float>(kRings - 1)));
    ++start[s.ring[j] + 1];
  }
  for (size_t r = 1; r <= kRings; ++r) start[r] += start[r - 1];
  for (size_t r = 0; r < kRings; ++r) s.ring_end[r] = start[r + 1];
  // Padded to whole lanes with far-away points that no bound admits.
  const size_t padded = (m + kLanes - 1) / kLanes * kLanes;
  for (auto* v : {&s.x, &s.y, &s.z}) v->assign(padded, std::numeric_limits<float>::max());
  s.dist.resize(padded);
  s.sorted_idx.resize(m);
  for (auto* v : {&s.chosen, &s.between_slot}) v->resize(padded);
  s.between_dist.resize(padded);
  for (auto* v : {&s.work, &s.spare}) v->resize(std::max(padded, v->size()));
  for (size_t j = 0; j < m; ++j) {
    const uint32_t at = start[s.ring[j]]++;
    const uint32_t c = s.idx[j];
    s.sorted_idx[at] = c;
    s.x[at] = points[c].x();
    s.y[at] = points[c].y();
    s.z[at] = points[c].z();
  }
  s.idx.swap(s.sorted_idx);
}

// Fills s.idx with the points within r_c + 2 extent of the block's centre
// c and returns r_c, c's k-th nearest distance. Neighbouring blocks have
// similar spacing, so one radius search with the previous block's r_c (and
// a margin) mostly suffices: it holds c's k nearest when it returns at
// least k points of which the k-th nearest fits the radius; otherwise a
// k-nearest search measures r_c first.
float GatherCandidates(const KdTree& tree, const Eigen::Vector3f& centre, float extent, size_t k, Scratch& s,
                       float& radius_needed) {
  if (s.previous_centre_kth > 0.0f) {
    const float radius = (s.previous_centre_kth * 1.25f + 2.0f * extent) * (1.0f + kSlack);
    tree.Radius(centre, radius, s.idx, s.d2);
    const size_t m = s.idx.size();
    if (m >= k) {
      for (auto* v : {&s.work, &s.spare}) v->resize(std::max(m, v->size()));
      for (size_t j = 0; j < m; ++j) s.work[j] = Key(s.d2[j], static_cast<uint32_t>(j));
      const uint32_t bits = DistanceBits(KthSmallest(s.work.data(), s.spare.data(), m, k));
      float kth_sq;
      std::memcpy(&kth_sq, &bits, sizeof kth_sq);
      const float centre_kth = std::sqrt(kth_sq);
      const float needed = std::max((centre_kth + 2.0f * extent) * (1.0f + kSlack), kMinRadius);
      if (needed <= radius) {
        // Keep the candidates within the radius needed (in search order).
        const float needed_sq = needed * needed;
        size_t kept = 0;
        for (size_t j = 0; j < m; ++j) {
          s.idx[kept] = s.idx[j];
          s.d2[kept] = s.d2[j];
          kept += s.d2[j] <= needed_sq;
        }
        s.idx.resize(kept);
        s.d2.resize(kept);
        s.previous_centre_kth = centre_kth;
        radius_needed = needed;
        return centre_kth;
      }
    }
  }
  tree.Knn(centre, static_cast<int>(k), s.idx, s.d2);
  const float centre_kth = std::sqrt(s.d2.back());
  radius_needed = std::max((centre_kth + 2.0f * extent) * (1.0f + kSlack), kMinRadius);
  tree.Radius(centre, radius_needed, s.idx, s.d2);
  s.previous_centre_kth = centre_kth;
  return centre_kth;
}

// The k nearest of each point of one block. All points within r_p of a
// block point p (r_p: its k-th nearest distance) lie within R = r_c + 2 e
// of the block's centre c (r_c: c's k-th nearest distance, e: the largest
// |p - c|), because r_p <= |p - c| + r_c. So one radius search of R around
// c gives every block point a candidate set that holds its k nearest, and
// each picks them by brute force.
void BlockNeighbors(std::span<const Eigen::Vector3f> points, const KdTree& tree, std::span<const uint32_t> rank,
                    std::span<const uint32_t> block, size_t k, Scratch& s, NeighborLists& lists,
                    const NeighborVisitor& visit) {
  Eigen::AlignedBox3f box;
  for (const uint32_t i : block) box.extend(points[i]);
  const Eigen::Vector3f centre = box.center();
  float extent = 0.0f;
  for (const uint32_t i : block) extent = std::max(extent, (points[i] - centre).norm());
  float radius = 0.0f;
  const float centre_kth = GatherCandidates(tree, centre, extent, k, s, radius);
  const float ring_scale = radius > 0.0f ? static_cast<float>(kRings) / radius : 0.0f;
  SortIntoRings(points, ring_scale, s);
  // Bounds on r_p keep the selection short. Every point q whose k-th
  // distance r_q is known bounds it on both sides, r_q - |p - q| <= r_p <=
  // r_q + |p - q|: the centre, and the nearest of the block's points done
  // before p.
  s.done_x.clear();
  s.done_y.clear();
  s.done_z.clear();
  s.done_kth.clear();
  for (const uint32_t i : block) {
    const Eigen::Vector3f p = points[i];
    const float to_centre = (p - centre).norm();
    float upper = to_centre + centre_kth, lower = centre_kth - to_centre;
    float nearest_sq = std::numeric_limits<float>::infinity();
    size_t nearest = 0;
    for (size_t q = 0; q < s.done_kth.size(); ++q) {
      const float dx = p.x() - s.done_x[q], dy = p.y() - s.done_y[q], dz = p.z() - s.done_z[q];
      const float d = dx * dx + dy * dy + dz * dz;
      nearest = d < nearest_sq ? q : nearest;
      nearest_sq = std::min(nearest_sq, d);
    }
    if (!s.done_kth.empty()) {
      const float step = std::sqrt(nearest_sq);
      upper = std::min(upper, s.done_kth[nearest] + step);
      lower = std::max(lower, s.done_kth[nearest] - step);
    }
    const float bound = upper * (1.0f + kSlack);
    // What is nearer than the lower bound is in p's list.
    const float inner = std::max(lower, 0.0f) * (1.0f - kSlack);
    uint32_t* out = lists.indices.data() + static_cast<size_t>(i) * k;
    // p's k nearest lie within |p - c| + r_p of c: the rings up to there.
    const float reach = (to_centre + bound) * (1.0f + kSlack) * ring_scale;
    const size_t prefix = s.ring_end[static_cast<size_t>(std::min(reach, static_cast<float>(kRings - 1)))];
    float kth_sq = 0.0f;
    if (SelectNearest(p, inner * inner, bound * bound, k, prefix, rank, s, kth_sq)) {
      std::copy(s.chosen.begin(), s.chosen.begin() + static_cast<std::ptrdiff_t>(k), out);
    } else {  // never seen; stays exact should rounding ever defeat the slack
      std::vector<uint32_t> idx;
      std::vector<float> d2;
      tree.Knn(p, static_cast<int>(k), idx, d2);
      idx.resize(k, i);
      std::copy(idx.begin(), idx.end(), out);
      kth_sq = d2.back();
    }
    s.done_x.push_back(p.x());
    s.done_y.push_back(p.y());
    s.done_z.push_back(p.z());
    s.done_kth.push_back(std::sqrt(kth_sq));
    if (visit) visit(i, {out, k});
  }
}

}  // namespace

Result<NeighborLists> FindNeighborLists(std::span<const Eigen::Vector3f> points, const KdTree& tree,
                                        const NeighborListOptions& options, const Progress& progress,
                                        const NeighborVisitor& visit) {
  if (options.k < 1 || options.k > 1000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "neighbour lists: k must be in 1..1000, got " + std::to_string(options.k));
  }
  if (points.empty()) return MakeError(ErrorCode::kInvalidData, "neighbour lists: the cloud is empty");
  if (tree.size() != points.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "neighbour lists: the k-d tree was built on another cloud");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidData, "neighbour lists: point " + std::to_string(i) + " is not finite");
    }
  }
  if (!options.tie_rank.empty() && options.tie_rank.size() != points.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "neighbour lists: tie_rank has " +
                                                      std::to_string(options.tie_rank.size()) + " entries for " +
                                                      std::to_string(points.size()) + " points");
  }
  NeighborLists lists;
  lists.k = static_cast<int>(std::min<size_t>(static_cast<size_t>(options.k), points.size()));
  const size_t k = static_cast<size_t>(lists.k);
  lists.indices.resize(points.size() * k);
  const SpatialBlocks blocks = MakeSpatialBlocks(points, kBlockPoints, options.threads);
  std::vector<Scratch> scratch(static_cast<size_t>(ResolveThreadCount(options.threads)));
  // Each point's list depends only on the points (and ranks), so the lists
  // are the same for any thread count and chunking.
  const bool ok = ParallelFor(blocks.count(), 64, options.threads, [&](size_t begin, size_t end, int thread) {
    for (size_t b = begin; b < end; ++b) {
      BlockNeighbors(points, tree, options.tie_rank, blocks.block(b), k, scratch[static_cast<size_t>(thread)], lists,
                     visit);
    }
  }, progress, "neighbours");
  if (!ok) return MakeError(ErrorCode::kCancelled, "neighbour lists cancelled");
  return lists;
}

}  // namespace asbuilt
