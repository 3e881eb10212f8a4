#include "core/reconstruction/patch_match_stereo.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/parallel_for.h"

namespace asbuilt::reconstruction {
namespace {

// SplitMix64: a pixel's random stream from (seed, pixel, iteration).
struct PixelRng {
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
};

PixelRng RngFor(uint64_t seed, size_t pixel, int round) {
  PixelRng rng{seed * 0x2545F4914F6CDD1Dull ^ (static_cast<uint64_t>(pixel) << 8) ^ static_cast<uint64_t>(round)};
  rng.Next();
  return rng;
}

struct Plane {
  double depth = 0.0;
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();
};

// A source view seen from the reference camera: x_src ~ A x_ref + b (n^T
// K_ref^-1 x_ref) / c for the plane n . X = c (Hartley & Zisserman 13.1).
struct SourceGeometry {
  const StereoView* view;
  Eigen::Matrix3d a;   // K_src R_rel K_ref^-1
  Eigen::Vector3d b;   // K_src t_rel
};

Eigen::Matrix3d Intrinsics(const StereoView& v) {
  Eigen::Matrix3d k;
  k << v.fx, 0, v.cx, 0, v.fy, v.cy, 0, 0, 1;
  return k;
}

// Precomputed per reference pixel: window sums of the reference grey.
struct WindowStats {
  float mean = 0.0f;
  float inv_norm = 0.0f;  // 1 / sqrt(sum (r - mean)^2); 0 = untextured
};

class PatchMatcher {
 public:
  PatchMatcher(const StereoView& ref, const std::vector<const StereoView*>& sources, double min_depth,
               double max_depth, const PatchMatchOptions& options)
      : ref_(ref), options_(options), min_depth_(min_depth), max_depth_(max_depth) {
    const Eigen::Matrix3d k_ref_inv = Intrinsics(ref).inverse();
    k_ref_inv_t_ = k_ref_inv.transpose();
    for (const StereoView* s : sources) {
      const Eigen::Matrix3d r_rel = s->rotation * ref.rotation.transpose();
      const Eigen::Vector3d t_rel = s->translation - r_rel * ref.translation;
      const Eigen::Matrix3d k = Intrinsics(*s);
      sources_.push_back({s, k * r_rel * k_ref_inv, k * t_rel});
    }
    best_views_ = std::max<size_t>(1, (sources_.size() + 1) / 2);
    for (int d = -options.window_radius; d <= options.window_radius; d += options.window_step) offsets_.push_back(d);
    const size_t n = static_cast<size_t>(ref.width) * ref.height;
    planes_.resize(n);
    costs_.assign(n, 2.0f);
    stats_.resize(n);
  }

  bool Run(const Progress& progress) {
    const int threads = options_.threads;
    auto rows = [this](int round, auto&& per_pixel) {
      return [this, round, per_pixel](size_t begin, size_t end, int) {
        for (size_t y = begin; y < end; ++y) {
          for (int x = 0; x < ref_.width; ++x) per_pixel(x, static_cast<int>(y), round);
        }
      };
    };
    if (!ParallelFor(ref_.height, 4, threads, rows(0, [this](int x, int y, int r) { Initialise(x, y, r); }))) return false;
    const int passes = 2 * options_.iterations;
    for (int pass = 0; pass < passes; ++pass) {
      if (!progress.Update("patch match", static_cast<double>(pass) / passes)) return false;
      const int colour = pass % 2;
      const int round = 1 + pass;
      if (!ParallelFor(ref_.height, 4, threads, rows(round, [this, colour](int x, int y, int r) {
                         if (((x + y) & 1) == colour) Improve(x, y, r);
                       }))) {
        return false;
      }
    }
    return progress.Update("patch match", 1.0);
  }

  DepthMap Result() const {
    DepthMap map;
    map.width = ref_.width;
    map.height = ref_.height;
    const size_t n = planes_.size();
    map.depth.assign(n, 0.0f);
    map.normal.assign(n, Eigen::Vector3f::Zero());
    map.cost = costs_;
    const float max_cost = static_cast<float>(1.0 - options_.min_ncc);
    for (size_t i = 0; i < n; ++i) {
      if (stats_[i].inv_norm == 0.0f || !(costs_[i] < max_cost)) continue;
      map.depth[i] = static_cast<float>(planes_[i].depth);
      map.normal[i] = planes_[i].normal.cast<float>();
    }
    return map;
  }

 private:
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * ref_.width + x; }

  void ComputeStats(int x, int y) {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int dy : offsets_) {
      for (int dx : offsets_) {
        const int xx = std::clamp(x + dx, 0, ref_.width - 1), yy = std::clamp(y + dy, 0, ref_.height - 1);
        const double v = ref_.gray.At(xx, yy);
        sum += v, sum2 += v * v, ++n;
      }
    }
    const double mean = sum / n;
    const double var = std::max(0.0, sum2 - sum * mean);
    WindowStats& s = stats_[Index(x, y)];
    s.mean = static_cast<float>(mean);
    s.inv_norm = std::sqrt(var / n) < options_.min_texture ? 0.0f : static_cast<float>(1.0 / std::sqrt(var));
  }

  Eigen::Vector3d RandomNormal(PixelRng& rng, const Eigen::Vector3d& ray) const {
    // Uniform on the sphere, flipped to face the camera; tilted no more
    // than ~80 degrees from the ray (steeper planes are not seen anyway).
    for (;;) {
      const double z = 2.0 * rng.Uniform() - 1.0, phi = 6.283185307179586 * rng.Uniform();
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      Eigen::Vector3d n(r * std::cos(phi), r * std::sin(phi), z);
      if (n.dot(ray) > 0.0) n = -n;
      if (-n.dot(ray.normalized()) > 0.17) return n;
    }
  }

  double RandomDepth(PixelRng& rng) const {
    const double lo = 1.0 / max_depth_, hi = 1.0 / min_depth_;  // uniform in inverse depth: disparity-like
    return 1.0 / (lo + (hi - lo) * rng.Uniform());
  }

  void Initialise(int x, int y, int round) {
    ComputeStats(x, y);
    const size_t i = Index(x, y);
    if (stats_[i].inv_norm == 0.0f) return;
    PixelRng rng = RngFor(options_.seed, i, round);
    const Eigen::Vector3d ray = ref_.Ray(x + 0.5, y + 0.5);
    Plane p{RandomDepth(rng), RandomNormal(rng, ray)};
    planes_[i] = p;
    costs_[i] = Cost(x, y, p);
  }

  // The neighbour's plane, intersected with this pixel's ray.
  bool Continue(const Plane& from, int fx, int fy, int x, int y, Plane& out) const {
    const Eigen::Vector3d c_ray = ref_.Ray(fx + 0.5, fy + 0.5), ray = ref_.Ray(x + 0.5, y + 0.5);
    const double c = from.normal.dot(from.depth * c_ray);
    const double denom = from.normal.dot(ray);
    if (!(denom < -1e-6)) return false;
    out.depth = c / denom;
    out.normal = from.normal;
    return out.depth >= min_depth_ && out.depth <= max_depth_;
  }

  void Try(int x, int y, const Plane& candidate) {
    const size_t i = Index(x, y);
    // Once a surface has spread, most neighbours offer the plane the pixel
    // already has: scoring it again would change nothing.
    const Plane& current = planes_[i];
    if (candidate.normal == current.normal && std::abs(candidate.depth - current.depth) <= 1e-9 * current.depth) return;
    const float cost = Cost(x, y, candidate);
    if (cost < costs_[i]) costs_[i] = cost, planes_[i] = candidate;
  }

  void Improve(int x, int y, int round) {
    const size_t i = Index(x, y);
    if (stats_[i].inv_norm == 0.0f) return;
    static constexpr std::array<std::array<int, 2>, 8> kNeighbours = {
        {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-3, 0}, {3, 0}, {0, -3}, {0, 3}}};
    for (const auto& [dx, dy] : kNeighbours) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= ref_.width || ny >= ref_.height) continue;
      const size_t j = Index(nx, ny);
      if (stats_[j].inv_norm == 0.0f) continue;
      Plane candidate;
      if (Continue(planes_[j], nx, ny, x, y, candidate)) Try(x, y, candidate);
    }
    // Refinement: perturb depth and normal by a range that halves each
    // round, and one fresh random plane to escape a wrong basin.
    PixelRng rng = RngFor(options_.seed, i, round);
    const Eigen::Vector3d ray = ref_.Ray(x + 0.5, y + 0.5);
    const double scale = std::pow(0.5, round / 2);
    for (int k = 0; k < 2; ++k) {
      Plane p = planes_[i];
      p.depth *= 1.0 + 0.1 * scale * (2.0 * rng.Uniform() - 1.0);
      const Eigen::Vector3d kick = RandomNormal(rng, ray);
      Eigen::Vector3d n = (p.normal + 0.6 * scale * kick).normalized();
      if (n.dot(ray) >= 0.0) n = p.normal;
      p.normal = n;
      if (p.depth >= min_depth_ && p.depth <= max_depth_) Try(x, y, p);
    }
    Try(x, y, Plane{RandomDepth(rng), RandomNormal(rng, ray)});
  }

  // The reference window around (x, y): its sample positions (clamped at
  // the image border) and its grey values minus their mean, gathered once
  // per hypothesis and shared by all source views.
  struct Window {
    std::array<float, 65> u, v;  // radius 32, step 1: 65 samples a side
    std::array<float, 65 * 65> r;
    int n = 0;
  };

  void GatherWindow(int x, int y, Window& w) const {
    const WindowStats& stats = stats_[Index(x, y)];
    w.n = static_cast<int>(offsets_.size());
    for (int k = 0; k < w.n; ++k) {
      w.u[k] = static_cast<float>(std::clamp(x + offsets_[k], 0, ref_.width - 1)) + 0.5f;
      w.v[k] = static_cast<float>(std::clamp(y + offsets_[k], 0, ref_.height - 1)) + 0.5f;
    }
    for (int row = 0; row < w.n; ++row) {
      const int yy = static_cast<int>(w.v[row]);
      for (int col = 0; col < w.n; ++col) {
        w.r[row * w.n + col] = ref_.gray.At(static_cast<int>(w.u[col]), yy) - stats.mean;
      }
    }
  }

  float Cost(int x, int y, const Plane& plane) const {
    const Eigen::Vector3d ray = ref_.Ray(x + 0.5, y + 0.5);
    const double c = plane.normal.dot(plane.depth * ray);
    if (!(c < 0.0)) return 2.0f;
    const Eigen::Vector3d m = k_ref_inv_t_ * plane.normal / c;
    const WindowStats& stats = stats_[Index(x, y)];
    thread_local Window window;
    GatherWindow(x, y, window);
    std::array<float, 64> view_costs;
    const size_t views = std::min<size_t>(sources_.size(), view_costs.size());
    for (size_t s = 0; s < views; ++s) {
      const Eigen::Matrix3f h = (sources_[s].a + sources_[s].b * m.transpose()).cast<float>();
      view_costs[s] = ViewCost(window, h, sources_[s].view->gray, stats);
    }
    const size_t k = std::min(best_views_, views);
    std::partial_sort(view_costs.begin(), view_costs.begin() + k, view_costs.begin() + views);
    float sum = 0.0f;
    for (size_t i = 0; i < k; ++i) sum += view_costs[i];
    return sum / static_cast<float>(k);
  }

  // 1 - NCC of the window with its image under the homography; 2 when the
  // window leaves the source image or falls behind it.
  static float ViewCost(const Window& w, const Eigen::Matrix3f& h, const GrayImage& src, const WindowStats& stats) {
    const float max_x = static_cast<float>(src.width) - 1.0f, max_y = static_cast<float>(src.height) - 1.0f;
    float sum_s = 0.0f, sum_ss = 0.0f, sum_rs = 0.0f;
    for (int row = 0; row < w.n; ++row) {
      const float v = w.v[row];
      const float bx = h(0, 1) * v + h(0, 2), by = h(1, 1) * v + h(1, 2), bz = h(2, 1) * v + h(2, 2);
      const float* r = w.r.data() + row * w.n;
      for (int col = 0; col < w.n; ++col) {
        const float u = w.u[col];
        const float z = h(2, 0) * u + bz;
        if (!(z > 1e-9f)) return 2.0f;
        const float inv = 1.0f / z;
        // Image point -> pixel-centre grid (the 0.5 offset of GrayImage).
        const float px = (h(0, 0) * u + bx) * inv - 0.5f, py = (h(1, 0) * u + by) * inv - 0.5f;
        if (!(px >= 0.0f && py >= 0.0f && px < max_x && py < max_y)) return 2.0f;
        const int x0 = static_cast<int>(px), y0 = static_cast<int>(py);
        const float fx = px - x0, fy = py - y0;
        const float* p = src.values.data() + static_cast<size_t>(y0) * src.width + x0;
        const float top = p[0] + fx * (p[1] - p[0]);
        const float bottom = p[src.width] + fx * (p[src.width + 1] - p[src.width]);
        const float value = top + fy * (bottom - top);
        sum_s += value, sum_ss += value * value, sum_rs += r[col] * value;
      }
    }
    const float n = static_cast<float>(w.n * w.n);
    const float var_s = sum_ss - sum_s * sum_s / n;
    if (var_s < 1e-8f) return 1.0f;
    // sum (r - mean_r)(s - mean_s) = sum (r - mean_r) s.
    const float ncc = sum_rs * stats.inv_norm / std::sqrt(var_s);
    return 1.0f - std::clamp(ncc, -1.0f, 1.0f);
  }

  const StereoView& ref_;
  const PatchMatchOptions& options_;
  double min_depth_, max_depth_;
  Eigen::Matrix3d k_ref_inv_t_;
  std::vector<SourceGeometry> sources_;
  size_t best_views_ = 1;
  std::vector<int> offsets_;
  std::vector<Plane> planes_;
  std::vector<float> costs_;
  std::vector<WindowStats> stats_;
};

Status CheckOptions(const std::vector<const StereoView*>& sources, double min_depth, double max_depth,
                    const PatchMatchOptions& o) {
  if (sources.empty()) return MakeError(ErrorCode::kInvalidArgument, "patch match: no source view");
  if (sources.size() > 64) return MakeError(ErrorCode::kInvalidArgument, "patch match: more than 64 source views");
  if (!(min_depth > 0.0) || !(max_depth > min_depth) || !std::isfinite(max_depth)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("patch match: depth range [{}, {}] is not 0 < min < max",
                                                              min_depth, max_depth));
  }
  if (o.window_radius < 1 || o.window_radius > 32 || o.window_step < 1 || o.window_step > o.window_radius ||
      o.iterations < 1 || o.iterations > 100 || !(o.min_ncc > -1.0 && o.min_ncc < 1.0) || !(o.min_texture >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "patch match: window_radius 1..32, window_step 1..radius, iterations 1..100, min_ncc in (-1, 1)");
  }
  return Status::Ok();
}

}  // namespace

size_t DepthMap::ValidCount() const {
  return static_cast<size_t>(std::count_if(depth.begin(), depth.end(), [](float d) { return d > 0.0f; }));
}

Result<DepthMap> ComputeDepthMap(const StereoView& reference, const std::vector<const StereoView*>& sources,
                                 double min_depth, double max_depth, const PatchMatchOptions& options,
                                 const Progress& progress) {
  if (auto st = CheckOptions(sources, min_depth, max_depth, options); !st.ok()) return st.error();
  PatchMatcher matcher(reference, sources, min_depth, max_depth, options);
  if (!matcher.Run(progress)) {
    return MakeError(ErrorCode::kCancelled, fmt::format("cancelled during patch match of {}", reference.name));
  }
  return matcher.Result();
}

}  // namespace asbuilt::reconstruction
