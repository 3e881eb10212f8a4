#include "core/synth/tls_scanner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/common/parallel_for.h"
#include "core/synth/point_buffer.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kFootprintRays = 8;
constexpr double kCentreWeight = 0.4;  // of a Gaussian-like beam profile; the ring shares the rest
constexpr double kMixMin = 0.15;       // energy share of the second surface that makes a mixed pixel
constexpr size_t kColumnsPerChunk = 16;

Error Invalid(const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "tls scanner: " + what); }

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

struct Grid {
  int columns = 0, rows = 0;
  double azimuth0 = 0, elevation0 = 0, azimuth_step = 0, elevation_step = 0;
  bool wraps = false;  // a full turn: column -1 is the last column
};

Result<Grid> MakeGrid(const TlsOptions& o) {
  if (!(o.horizontal_step_deg > 0.0) || !std::isfinite(o.horizontal_step_deg) || o.horizontal_step_deg > 45.0) {
    return Invalid("horizontal_step_deg must be in (0, 45]");
  }
  if (!(o.vertical_step_deg > 0.0) || !std::isfinite(o.vertical_step_deg) || o.vertical_step_deg > 45.0) {
    return Invalid("vertical_step_deg must be in (0, 45]");
  }
  const double h_span = o.horizontal_max_deg - o.horizontal_min_deg;
  if (!std::isfinite(h_span) || !(h_span > 0.0) || h_span > 360.0 + 1e-9) {
    return Invalid("horizontal_min_deg < horizontal_max_deg, at most 360 apart, is required");
  }
  if (!InRange(o.vertical_min_deg, -90, 90) || !InRange(o.vertical_max_deg, -90, 90) ||
      !(o.vertical_min_deg < o.vertical_max_deg)) {
    return Invalid("vertical_min_deg < vertical_max_deg within [-90, 90] is required");
  }
  Grid g;
  g.wraps = h_span >= 360.0 - 1e-9;
  const double columns = std::floor(h_span / o.horizontal_step_deg + 1e-9) + (g.wraps ? 0 : 1);
  const double rows = std::floor((o.vertical_max_deg - o.vertical_min_deg) / o.vertical_step_deg + 1e-9) + 1;
  if (columns * rows > 1e8) return Invalid("steps give more than 1e8 rays per station");
  g.columns = static_cast<int>(columns);
  g.rows = static_cast<int>(rows);
  g.azimuth0 = o.horizontal_min_deg * kDeg;
  g.elevation0 = o.vertical_min_deg * kDeg;
  g.azimuth_step = o.horizontal_step_deg * kDeg;
  g.elevation_step = o.vertical_step_deg * kDeg;
  return g;
}

Status Validate(const TlsOptions& o) {
  if (o.stations.empty()) return Invalid("stations is empty: at least one station is needed");
  for (size_t i = 0; i < o.stations.size(); ++i) {
    if (!o.stations[i].allFinite()) return Invalid("stations[" + std::to_string(i) + "] is not finite");
  }
  if (!InRange(o.min_range_m, 0.0, 1e4)) return Invalid("min_range_m must be in [0, 1e4]");
  if (!InRange(o.max_range_m, 0.0, 1e5) || !(o.max_range_m > o.min_range_m)) {
    return Invalid("max_range_m must be finite and > min_range_m");
  }
  if (!InRange(o.range_noise_sigma_m, 0.0, 1.0)) return Invalid("range_noise_sigma_m must be in [0, 1]");
  if (!InRange(o.angular_jitter_sigma_rad, 0.0, 0.01)) return Invalid("angular_jitter_sigma_rad must be in [0, 0.01]");
  if (!InRange(o.beam_exit_diameter_m, 0.0, 1.0)) return Invalid("beam_exit_diameter_m must be in [0, 1]");
  if (!InRange(o.beam_divergence_rad, 0.0, 0.1)) return Invalid("beam_divergence_rad must be in [0, 0.1]");
  if (!InRange(o.mixed_pixel_min_separation_m, 0.0, 100.0)) {
    return Invalid("mixed_pixel_min_separation_m must be in [0, 100]");
  }
  if (!InRange(o.outlier_fraction, 0.0, 0.5)) return Invalid("outlier_fraction must be in [0, 0.5]");
  if (!InRange(o.grazing_dropout_start_deg, 0.0, 90.0) || !InRange(o.grazing_dropout_full_deg, 0.0, 90.0) ||
      !(o.grazing_dropout_start_deg < o.grazing_dropout_full_deg)) {
    return Invalid("need 0 <= grazing_dropout_start_deg < grazing_dropout_full_deg <= 90");
  }
  return Status::Ok();
}

Vector3d Direction(double azimuth, double elevation) {
  const double c = std::cos(elevation);
  return {c * std::cos(azimuth), c * std::sin(azimuth), std::sin(elevation)};
}

// What the central beam of one pulse hit.
struct Pulse {
  Vector3d nominal;  // reported direction
  Vector3d beam;     // true direction (with encoder jitter)
  std::optional<SceneHit> hit;
};

// Identifies the primitive part a pulse hit; -1 for no hit.
int64_t HitKey(const Pulse& p) {
  if (!p.hit) return -1;
  return (static_cast<int64_t>(p.hit->object_id) << 24) | (static_cast<int64_t>(p.hit->surface) << 12) |
         static_cast<int64_t>(p.hit->part);
}

class StationScan {
 public:
  StationScan(const Scene& scene, const TlsOptions& o, const Grid& g, uint64_t seed, int station)
      : scene_(scene), o_(o), g_(g), seed_(seed), station_(station), origin_(o.stations[static_cast<size_t>(station)]) {}

  void ScanChunk(int c0, int c1, PointBuffer& out) const;

 private:
  void CastColumn(int column, std::vector<Pulse>& pulses) const;
  bool AtEdge(const std::vector<Pulse>* cols[3], int row) const;
  // The energy-weighted range when the footprint mixes surfaces, else nullopt.
  std::optional<double> MixedRange(const Pulse& p, PointBuffer& out) const;
  void Emit(const Pulse& p, bool at_edge, Rng& rng, PointBuffer& out) const;
  double Reflectance(int32_t object) const { return scene_.object(object).material.reflectance; }

  const Scene& scene_;
  const TlsOptions& o_;
  const Grid& g_;
  uint64_t seed_;
  int station_;
  Vector3d origin_;
};

void StationScan::CastColumn(int column, std::vector<Pulse>& pulses) const {
  // Jitter comes from a stream per column, so a column cast again as a
  // neighbour of another chunk is bit-identical.
  Rng jitter(DeriveSeed(seed_, 2 * static_cast<uint64_t>(station_), static_cast<uint64_t>(column)));
  pulses.resize(static_cast<size_t>(g_.rows));
  const double azimuth = g_.azimuth0 + column * g_.azimuth_step;
  for (int row = 0; row < g_.rows; ++row) {
    const double elevation = g_.elevation0 + row * g_.elevation_step;
    Pulse& p = pulses[static_cast<size_t>(row)];
    p.nominal = Direction(azimuth, elevation);
    const double da = o_.angular_jitter_sigma_rad * jitter.Normal();
    const double de = o_.angular_jitter_sigma_rad * jitter.Normal();
    p.beam = Direction(azimuth + da, elevation + de);
    Ray ray{origin_, p.beam, 1e-6, o_.max_range_m};
    p.hit = scene_.Intersect(ray);
  }
}

bool StationScan::AtEdge(const std::vector<Pulse>* cols[3], int row) const {
  const std::vector<Pulse>& mid = *cols[1];
  const int64_t key = HitKey(mid[static_cast<size_t>(row)]);
  if (row > 0 && HitKey(mid[static_cast<size_t>(row - 1)]) != key) return true;
  if (row + 1 < g_.rows && HitKey(mid[static_cast<size_t>(row + 1)]) != key) return true;
  for (int side : {0, 2}) {
    if (cols[side] && HitKey((*cols[side])[static_cast<size_t>(row)]) != key) return true;
  }
  return false;
}

std::optional<double> StationScan::MixedRange(const Pulse& p, PointBuffer& out) const {
  const double t = p.hit->t;
  // Angular radius of the footprint: exit aperture plus half the divergence.
  const double alpha = 0.5 * o_.beam_exit_diameter_m / t + 0.5 * o_.beam_divergence_rad;
  const Vector3d e1 = AnyPerpendicular(p.beam);
  const Vector3d e2 = p.beam.cross(e1);
  const double centre_energy = kCentreWeight * Reflectance(p.hit->object_id) * std::abs(p.hit->normal.dot(p.beam));
  double main_energy = centre_energy, other_energy = 0.0, weighted_range = centre_energy * t;
  const double ring_weight = (1.0 - kCentreWeight) / kFootprintRays;
  for (int k = 0; k < kFootprintRays; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kFootprintRays;
    const Vector3d dir = (p.beam + std::tan(alpha) * (std::cos(a) * e1 + std::sin(a) * e2)).normalized();
    ++out.stats.footprint_rays;
    const auto hit = scene_.Intersect(Ray{origin_, dir, 1e-6, o_.max_range_m});
    if (!hit) continue;
    // Returned energy: reflectance, incidence and the inverse square of range.
    const double energy = ring_weight * Reflectance(hit->object_id) * std::abs(hit->normal.dot(dir)) *
                          (t * t) / (hit->t * hit->t);
    weighted_range += energy * hit->t;
    (std::abs(hit->t - t) <= o_.mixed_pixel_min_separation_m ? main_energy : other_energy) += energy;
  }
  const double total = main_energy + other_energy;
  if (!(total > 0.0)) return std::nullopt;
  const double share = other_energy / total;
  if (share < kMixMin || share > 1.0 - kMixMin) return std::nullopt;
  return weighted_range / total;
}

void StationScan::Emit(const Pulse& p, bool at_edge, Rng& rng, PointBuffer& out) const {
  ++out.stats.rays;
  // Draw every random number a pulse may need up front: the stream then
  // stays aligned from pulse to pulse whatever happens to this one.
  const double u_drop = rng.Uniform(), u_outlier = rng.Uniform(), u_range = rng.Uniform();
  const double noise = rng.Normal();
  if (!p.hit || p.hit->t < o_.min_range_m) {
    ++out.stats.no_return;
    return;
  }
  const SceneHit& hit = *p.hit;
  const double cos_incidence = std::min(1.0, std::abs(hit.normal.dot(p.beam)));
  const double incidence_deg = std::acos(cos_incidence) / kDeg;
  if (incidence_deg > o_.grazing_dropout_start_deg) {
    const double drop = (incidence_deg - o_.grazing_dropout_start_deg) /
                        (o_.grazing_dropout_full_deg - o_.grazing_dropout_start_deg);
    if (u_drop < drop) {
      ++out.stats.grazing_dropped;
      return;
    }
  }
  double range = hit.t;
  int32_t label = Label(ClassOf(scene_.object(hit.object_id).truth.type));
  int32_t object = hit.object_id;
  if (o_.mixed_pixels && at_edge) {
    if (auto mixed = MixedRange(p, out)) {
      range = *mixed;
      label = Label(SynthClass::kMixedPixel);
      object = kNoObject;
      ++out.stats.mixed_pixels;
    }
  }
  if (object != kNoObject && u_outlier < o_.outlier_fraction && hit.t - 0.1 > o_.min_range_m) {
    range = o_.min_range_m + u_range * (hit.t - 0.1 - o_.min_range_m);  // a ghost before the surface
    label = Label(SynthClass::kOutlier);
    object = kNoObject;
    ++out.stats.outliers;
  }
  range += o_.range_noise_sigma_m * noise;
  const Material& material = scene_.object(hit.object_id).material;
  out.positions.push_back((origin_ + range * p.nominal).cast<float>());
  out.labels.push_back(label);
  out.object_ids.push_back(object);
  // Lambertian return, mildly attenuated with range, in [0, 1].
  out.intensity.push_back(static_cast<float>(material.reflectance * cos_incidence * std::exp(-hit.t / 150.0)));
  if (o_.normals) out.normals.push_back(hit.normal.cast<float>());
  if (o_.colors) out.colors.push_back(material.color);
  if (o_.part_ids) out.part_ids.push_back(object == kNoObject ? -1 : 100 * hit.surface + hit.part);
  if (o_.station_ids) out.station_ids.push_back(station_);
}

void StationScan::ScanChunk(int c0, int c1, PointBuffer& out) const {
  // Columns c0 - 1 .. c1 are cast so every column of the chunk knows both
  // neighbours (for the footprint edge test).
  auto wrap = [&](int c) -> int {
    if (c >= 0 && c < g_.columns) return c;
    if (!g_.wraps) return -1;
    return (c + g_.columns) % g_.columns;
  };
  std::vector<std::vector<Pulse>> cast(static_cast<size_t>(c1 - c0 + 2));
  std::vector<bool> present(cast.size(), false);
  for (int c = c0 - 1; c <= c1; ++c) {
    const int column = wrap(c);
    if (column < 0) continue;
    CastColumn(column, cast[static_cast<size_t>(c - c0 + 1)]);
    present[static_cast<size_t>(c - c0 + 1)] = true;
  }
  for (int c = c0; c < c1; ++c) {
    const size_t i = static_cast<size_t>(c - c0 + 1);
    const std::vector<Pulse>* cols[3] = {present[i - 1] ? &cast[i - 1] : nullptr, &cast[i],
                                         present[i + 1] ? &cast[i + 1] : nullptr};
    Rng rng(DeriveSeed(seed_, 2 * static_cast<uint64_t>(station_) + 1, static_cast<uint64_t>(c)));
    for (int row = 0; row < g_.rows; ++row) {
      Emit(cast[i][static_cast<size_t>(row)], AtEdge(cols, row), rng, out);
    }
  }
}

}  // namespace

Result<ScanResult> ScanTls(const Scene& scene, const TlsOptions& options, uint64_t seed) {
  if (!scene.finalized()) return MakeError(ErrorCode::kInternal, "tls scanner: scene is not finalized");
  if (Status s = Validate(options); !s.ok()) return s.error();
  auto grid = MakeGrid(options);
  if (!grid.ok()) return grid.error();
  const auto started = std::chrono::steady_clock::now();
  ScanResult result;
  result.cloud = PointCloud(scene.origin());
  const ChannelRequest request{options.normals, options.colors, true, options.part_ids, options.station_ids};
  const size_t stations = options.stations.size();
  for (size_t s = 0; s < stations; ++s) {
    const StationScan scan(scene, options, *grid, seed, static_cast<int>(s));
    const size_t columns = static_cast<size_t>(grid->columns);
    std::vector<PointBuffer> buffers((columns + kColumnsPerChunk - 1) / kColumnsPerChunk);
    const Progress progress = options.progress.Sub(static_cast<double>(s) / stations,
                                                   static_cast<double>(s + 1) / stations);
    const bool done = ParallelFor(
        columns, kColumnsPerChunk, options.threads,
        [&](size_t begin, size_t end, int) {
          scan.ScanChunk(static_cast<int>(begin), static_cast<int>(end), buffers[begin / kColumnsPerChunk]);
        },
        progress, "tls scan");
    if (!done) return MakeError(ErrorCode::kCancelled, "tls scanner: cancelled");
    AppendBuffers(buffers, request, result.cloud, result.stats);
    result.acquisition.positions.push_back(scene.origin() + options.stations[s]);
  }
  result.acquisition.kind = "tls";
  result.acquisition.noise_sigma_m = options.range_noise_sigma_m;
  result.acquisition.points = result.stats.points;
  result.acquisition.outlier_points = result.stats.outliers;
  result.acquisition.mixed_pixel_points = result.stats.mixed_pixels;
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace asbuilt::synth
