#include "core/synth/uav_image_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/parallel_for.h"
#include "core/synth/procedural_texture.h"
#include "core/synth/rng.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

constexpr double kShadowBias = 1e-4;  // m off the surface, so a shadow ray does not hit its own face

double SrgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
uint8_t LinearToSrgb8(double c) {
  c = std::clamp(c, 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<uint8_t>(std::lround(s * 255.0));
}

Vector3d LinearColor(const Rgb16& c) {
  return Vector3d(SrgbToLinear(c.r / 65535.0), SrgbToLinear(c.g / 65535.0), SrgbToLinear(c.b / 65535.0));
}

// SplitMix64 (a full mt19937 per pixel costs more than its rays).
class PixelJitter {
 public:
  explicit PixelJitter(uint64_t seed) : state_(seed) {}
  double Uniform() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t state_;
};

struct Look {
  SurfaceLook look = SurfaceLook::kPaint;
  Vector3d base = Vector3d::Constant(0.2);
};

// What the renderer needs of the scene, resolved once per image.
class Shader {
 public:
  Shader(const Scene& scene, const UavRenderOptions& o, uint64_t seed)
      : scene_(scene), o_(o), seed_(seed), sun_(o.sun_direction.normalized()) {
    ground_.look = SurfaceLook::kGravel;
    ground_.base = LinearColor(StandardMaterial("soil").color);
    for (const SceneObject& object : scene.objects()) {
      Look look{LookForMaterial(object.material.name), LinearColor(object.material.color)};
      if (object.truth.type == ObjectType::kGround || object.truth.type == ObjectType::kFloor) ground_ = look;
      looks_.push_back(look);
    }
  }

  struct Sample {
    Vector3d color;
    double t = std::numeric_limits<double>::infinity();
    int32_t object = kNoObject;
  };

  Sample Trace(const Ray& ray) const {
    Sample s;
    Vector3d normal;
    const Look* look = nullptr;
    if (auto hit = scene_.Intersect(ray)) {
      s.t = hit->t;
      s.object = hit->object_id;
      normal = hit->normal;
      look = &looks_[static_cast<size_t>(hit->object_id)];
    } else if (o_.infinite_ground && ray.direction.z() < 0.0 && ray.origin.z() > scene_.ground_z()) {
      s.t = (scene_.ground_z() - ray.origin.z()) / ray.direction.z();
      normal = Vector3d::UnitZ();
      look = &ground_;
    } else {
      s.color = Sky(ray.direction);
      return s;
    }
    if (normal.dot(ray.direction) > 0.0) normal = -normal;  // thin or open surfaces: light the side seen
    const Vector3d p = ray.At(s.t);
    const Vector3d textured = Albedo(look->look, look->base, p, normal, seed_);
    const Vector3d albedo = (look->base + o_.texture_contrast * (textured - look->base)).cwiseMax(0.0).cwiseMin(1.0);
    s.color = albedo * (o_.ambient + o_.sun_intensity * SunLight(p, normal));
    return s;
  }

 private:
  double SunLight(const Vector3d& p, const Vector3d& normal) const {
    const double cosine = normal.dot(sun_);
    if (cosine <= 0.0) return 0.0;
    if (o_.shadows) {
      Ray shadow;
      shadow.origin = p + kShadowBias * normal;
      shadow.direction = sun_;
      if (scene_.Occluded(shadow)) return 0.0;
    }
    return cosine;
  }

  static Vector3d Sky(const Vector3d& d) {
    const double up = std::clamp(d.z(), 0.0, 1.0);
    return Vector3d(0.62, 0.70, 0.82) * (1.0 - up) + Vector3d(0.20, 0.32, 0.62) * up;
  }

  const Scene& scene_;
  const UavRenderOptions& o_;
  uint64_t seed_;
  Vector3d sun_;
  Look ground_;
  std::vector<Look> looks_;
};

Status Validate(const Scene& scene, const PinholeCamera& camera, const UavRenderOptions& o) {
  auto bad = [](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "uav render: " + what); };
  if (!scene.finalized()) return MakeError(ErrorCode::kFailedPrecondition, "uav render: the scene is not finalised");
  if (Status s = ValidateRenderOptions(o); !s.ok()) return s;
  const CameraIntrinsics& k = camera.intrinsics;
  if (k.width < 1 || k.height < 1 || k.width > 16384 || k.height > 16384) return bad("image size out of [1, 16384]");
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy)) {
    return bad("focal lengths must be positive and finite");
  }
  if (!camera.pose.R.allFinite() || !camera.pose.t.allFinite()) return bad("the camera pose is not finite");
  return Status::Ok();
}

}  // namespace

Status ValidateRenderOptions(const UavRenderOptions& o) {
  auto bad = [](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "uav render: " + what); };
  const int spp = o.samples_per_pixel;
  if (spp != 1 && spp != 4 && spp != 9 && spp != 16) return bad("samples_per_pixel must be 1, 4, 9 or 16");
  if (!o.sun_direction.allFinite() || o.sun_direction.norm() == 0.0 || !(o.sun_direction.z() > 0.0)) {
    return bad("sun_direction must be finite and point above the horizon (z > 0)");
  }
  if (!std::isfinite(o.sun_intensity) || o.sun_intensity <= 0.0) return bad("sun_intensity must be positive");
  if (!std::isfinite(o.ambient) || o.ambient < 0.0) return bad("ambient must be >= 0");
  if (!(o.texture_contrast >= 0.0 && o.texture_contrast <= 2.0)) return bad("texture_contrast must be in [0, 2]");
  return Status::Ok();
}

Result<RenderedImage> RenderUavImage(const Scene& scene, const PinholeCamera& camera, const UavRenderOptions& options,
                                     uint64_t seed, const Progress& progress) {
  if (Status s = Validate(scene, camera, options); !s.ok()) return s.error();
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  RenderedImage image;
  image.width = w;
  image.height = h;
  image.rgb.assign(static_cast<size_t>(w) * h * 3, 0);
  if (options.depth_and_ids) {
    image.depth.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
    image.object_ids.assign(static_cast<size_t>(w) * h, kNoObject);
  }
  const Shader shader(scene, options, seed);
  const int strata = static_cast<int>(std::lround(std::sqrt(options.samples_per_pixel)));
  const Vector3d forward = camera.pose.R.row(2).transpose();
  const auto render_rows = [&](size_t begin, size_t end, int) {
    for (size_t row = begin; row < end; ++row) {
      for (int col = 0; col < w; ++col) {
        const size_t pixel = row * static_cast<size_t>(w) + static_cast<size_t>(col);
        Vector3d sum = Vector3d::Zero();
        // Stratified jitter, fixed per pixel by the seed: deterministic
        // anti-aliasing that does not alias into a regular pattern.
        PixelJitter rng(DeriveSeed(seed, 0x706978656cULL, pixel));
        for (int sy = 0; sy < strata; ++sy) {
          for (int sx = 0; sx < strata; ++sx) {
            const double jx = strata == 1 ? 0.5 : (sx + rng.Uniform()) / strata;
            const double jy = strata == 1 ? 0.5 : (sy + rng.Uniform()) / strata;
            sum += shader.Trace(camera.PixelRay(col + jx, static_cast<double>(row) + jy)).color;
          }
        }
        sum /= static_cast<double>(strata * strata);
        for (int c = 0; c < 3; ++c) image.rgb[pixel * 3 + static_cast<size_t>(c)] = LinearToSrgb8(sum[c]);
        if (options.depth_and_ids) {
          const Ray centre = camera.PixelRay(col + 0.5, static_cast<double>(row) + 0.5);
          const Shader::Sample s = shader.Trace(centre);
          image.depth[pixel] = static_cast<float>(s.t * centre.direction.dot(forward));
          image.object_ids[pixel] = s.object;
        }
      }
    }
  };
  if (!ParallelFor(static_cast<size_t>(h), 4, options.threads, render_rows, progress, "render")) {
    return MakeError(ErrorCode::kCancelled, "uav render: cancelled");
  }
  return image;
}

}  // namespace asbuilt::synth
