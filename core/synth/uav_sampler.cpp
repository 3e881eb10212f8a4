#include "core/synth/uav_sampler.h"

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
constexpr size_t kSamplesPerChunk = 4096;
constexpr double kShadowOffset = 1e-4;  // start shadow rays off the surface (m)

Error Invalid(const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "uav sampler: " + what); }

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

double TotalArea(const Scene& scene) {
  double area = 0.0;
  for (const auto& obj : scene.objects()) {
    for (const auto& s : obj.surfaces) area += s->Area();
  }
  return area;
}

Status Validate(const Scene& scene, const UavOptions& o) {
  if (!(o.density_per_m2 > 0.0) || !std::isfinite(o.density_per_m2)) {
    return Invalid("density_per_m2 must be finite and > 0");
  }
  if (TotalArea(scene) * o.density_per_m2 > 2e8) return Invalid("density_per_m2 would give more than 2e8 samples");
  if (!InRange(o.noise_sigma_m, 0.0, 1.0)) return Invalid("noise_sigma_m must be in [0, 1]");
  if (!InRange(o.flight_height_m, 1e-3, 1e4)) return Invalid("flight_height_m must be in (0, 1e4]");
  if (!(o.max_view_angle_deg > 0.0 && o.max_view_angle_deg <= 90.0)) {
    return Invalid("max_view_angle_deg must be in (0, 90]");
  }
  if (!InRange(o.outlier_fraction, 0.0, 0.5)) return Invalid("outlier_fraction must be in [0, 0.5]");
  for (size_t i = 0; i < o.cameras.size(); ++i) {
    if (!o.cameras[i].allFinite()) return Invalid("cameras[" + std::to_string(i) + "] is not finite");
  }
  return Status::Ok();
}

struct Sample {
  SurfaceSample s;
  int32_t object;
  int surface;
};

class Visibility {
 public:
  Visibility(const Scene& scene, const std::vector<Vector3d>& cameras, double max_view_angle_deg)
      : scene_(scene), cameras_(cameras), min_cos_(std::cos(max_view_angle_deg * std::numbers::pi / 180.0)) {}

  bool Seen(const SurfaceSample& s) const {
    const Vector3d from = s.position + kShadowOffset * s.normal;
    for (const Vector3d& c : cameras_) {
      const Vector3d to = c - from;
      const double distance = to.norm();
      if (distance <= 0.0) continue;
      const Vector3d dir = to / distance;
      // Normals point out of the solid (up for the ground): a camera
      // behind the surface cannot see it.
      if (s.normal.dot(dir) < min_cos_) continue;
      if (!scene_.Occluded(Ray{from, dir, 0.0, distance})) return true;
    }
    return false;
  }

 private:
  const Scene& scene_;
  const std::vector<Vector3d>& cameras_;
  double min_cos_;
};

Rgb16 Jitter(const Rgb16& c, Rng& rng) {
  // Photogrammetric colour varies with lighting and texture: +-4 %.
  const double f = 1.0 + 0.04 * (2.0 * rng.Uniform() - 1.0);
  auto scale = [f](uint16_t v) { return static_cast<uint16_t>(std::clamp(v * f, 0.0, 65535.0)); };
  return {scale(c.r), scale(c.g), scale(c.b)};
}

}  // namespace

std::vector<Vector3d> AutomaticFlightPlan(const Scene& scene, double flight_height_m) {
  const Eigen::AlignedBox3d box = scene.bounds();
  std::vector<Vector3d> cameras;
  // The scene's useful extent: its objects without the (huge) ground plane.
  Eigen::AlignedBox3d core;
  for (const auto& obj : scene.objects()) {
    if (obj.truth.type == ObjectType::kGround || obj.truth.type == ObjectType::kFloor) continue;
    for (const auto& s : obj.surfaces) core.extend(s->Bounds());
  }
  if (core.isEmpty()) core = box;
  const double top = box.max().z();
  // Nadir grid: 60-80 % overlap for a ~70 degree field of view is a spacing of
  // about 0.4 x the height.
  const double spacing = std::max(1.0, 0.4 * flight_height_m);
  const Eigen::Vector3d size = core.diagonal();
  const int nx = std::max(1, static_cast<int>(std::ceil(size.x() / spacing)) + 1);
  const int ny = std::max(1, static_cast<int>(std::ceil(size.y() / spacing)) + 1);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x = nx == 1 ? core.center().x() : core.min().x() + size.x() * i / (nx - 1);
      const double y = ny == 1 ? core.center().y() : core.min().y() + size.y() * j / (ny - 1);
      cameras.emplace_back(x, y, top + flight_height_m);
    }
  }
  // Oblique ring: facades and the sides of components.
  const double radius = 0.5 * std::hypot(size.x(), size.y()) + 0.7 * flight_height_m;
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16;
    cameras.push_back(core.center() + Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0) +
                      Vector3d(0, 0, top - core.center().z() + 0.6 * flight_height_m));
  }
  return cameras;
}

Result<ScanResult> SampleUav(const Scene& scene, const UavOptions& options, uint64_t seed) {
  if (!scene.finalized()) return MakeError(ErrorCode::kInternal, "uav sampler: scene is not finalized");
  if (Status s = Validate(scene, options); !s.ok()) return s.error();
  const auto started = std::chrono::steady_clock::now();
  const std::vector<Vector3d> cameras =
      options.cameras.empty() ? AutomaticFlightPlan(scene, options.flight_height_m) : options.cameras;

  // Area-uniform samples, one stream per surface (stable under scene edits
  // elsewhere and under threading).
  std::vector<Sample> samples;
  std::vector<SurfaceSample> drawn;
  for (const auto& obj : scene.objects()) {
    for (size_t i = 0; i < obj.surfaces.size(); ++i) {
      Rng rng(DeriveSeed(seed, static_cast<uint64_t>(obj.truth.id), i));
      drawn.clear();
      obj.surfaces[i]->SampleSurface(rng, options.density_per_m2, drawn);
      for (const auto& s : drawn) samples.push_back({s, obj.truth.id, static_cast<int>(i)});
    }
  }

  const Visibility visibility(scene, cameras, options.max_view_angle_deg);
  std::vector<PointBuffer> buffers((samples.size() + kSamplesPerChunk - 1) / kSamplesPerChunk);
  const bool done = ParallelFor(
      samples.size(), kSamplesPerChunk, options.threads,
      [&](size_t begin, size_t end, int) {
        PointBuffer& out = buffers[begin / kSamplesPerChunk];
        Rng rng(DeriveSeed(seed, 0x756176ULL, begin));
        for (size_t i = begin; i < end; ++i) {
          const Sample& sample = samples[i];
          ++out.stats.rays;
          const double n0 = rng.Normal(), n1 = rng.Normal(), n2 = rng.Normal();
          const double u_outlier = rng.Uniform(), u_offset = rng.Uniform();
          if (!visibility.Seen(sample.s)) {
            ++out.stats.no_return;
            continue;
          }
          const SceneObject& obj = scene.object(sample.object);
          Vector3d p = sample.s.position;
          int32_t object = sample.object;
          int32_t label = Label(ClassOf(obj.truth.type));
          if (u_outlier < options.outlier_fraction) {
            // A floating blob point: 5 to 50 cm off the surface.
            p += (0.05 + 0.45 * u_offset) * sample.s.normal;
            object = kNoObject;
            label = Label(SynthClass::kOutlier);
            ++out.stats.outliers;
          }
          const double sigma = options.noise_sigma_m;
          p += options.noise_along_normal ? Vector3d(sigma * n0 * sample.s.normal) : Vector3d(sigma * Vector3d(n0, n1, n2));
          out.positions.push_back(p.cast<float>());
          out.labels.push_back(label);
          out.object_ids.push_back(object);
          if (options.normals) out.normals.push_back(sample.s.normal.cast<float>());
          if (options.colors) out.colors.push_back(Jitter(obj.material.color, rng));
          if (options.part_ids) {
            out.part_ids.push_back(object == kNoObject ? -1 : 100 * sample.surface + sample.s.part);
          }
        }
      },
      options.progress, "uav sampling");
  if (!done) return MakeError(ErrorCode::kCancelled, "uav sampler: cancelled");

  ScanResult result;
  result.cloud = PointCloud(scene.origin());
  const ChannelRequest request{options.normals, options.colors, false, options.part_ids, false};
  AppendBuffers(buffers, request, result.cloud, result.stats);
  result.acquisition.kind = "uav";
  for (const auto& c : cameras) result.acquisition.positions.push_back(scene.origin() + c);
  result.acquisition.noise_sigma_m = options.noise_sigma_m;
  result.acquisition.points = result.stats.points;
  result.acquisition.outlier_points = result.stats.outliers;
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace asbuilt::synth
