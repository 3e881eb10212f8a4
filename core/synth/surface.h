// The surface primitives a synthetic scene is made of, behind one interface:
// ray casting (scanner), exact distance (tests, truth checks) and
// area-uniform sampling (the photogrammetric sampler).
//
// All coordinates are in the scene's local frame (metres from the scene
// origin), in double precision.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "core/synth/rng.h"

namespace asbuilt::synth {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit length
  double t_min = 0.0;
  double t_max = std::numeric_limits<double>::infinity();
  Eigen::Vector3d At(double t) const { return origin + t * direction; }
};

struct SurfaceHit {
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, outward (polygons: their normal)
  int part = 0;  // which face/part of the primitive (see each primitive's header)
};

struct SurfaceSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int part = 0;
};

class Surface {
 public:
  virtual ~Surface() = default;

  // Nearest intersection with t in (ray.t_min, ray.t_max), if any.
  virtual std::optional<SurfaceHit> Intersect(const Ray& ray) const = 0;
  // Unsigned Euclidean distance from p to the surface (not to the solid).
  virtual double Distance(const Eigen::Vector3d& p) const = 0;
  virtual double Area() const = 0;
  // Appends about Area() * density points, uniformly distributed by area
  // (the count is stochastically rounded, so the density holds on average).
  void SampleSurface(Rng& rng, double density, std::vector<SurfaceSample>& out) const;
  // Appends exactly `count` area-uniform samples.
  virtual void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const = 0;
  virtual Eigen::AlignedBox3d Bounds() const = 0;
  virtual std::string_view Kind() const = 0;
};

// A unit vector perpendicular to n (n unit).
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& n);

}  // namespace asbuilt::synth
