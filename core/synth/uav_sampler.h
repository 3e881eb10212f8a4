// A UAV photogrammetry stand-in: points drawn uniformly by area over every
// surface at a density, kept only where at least one camera of the flight
// sees them (shadow ray, and a viewing angle under max_view_angle_deg), so
// bottoms resting on the ground, the ground under a component, the
// undersides of pipes seen only from above, etc. are missing. Gaussian
// noise, isotropic or along the surface normal; colours from the materials.
//
// Deterministic for a seed, independent of the thread count.
#pragma once

#include <vector>

#include "core/common/progress.h"
#include "core/synth/scan_result.h"

namespace asbuilt::synth {

class Scene;

struct UavOptions {
  double density_per_m2 = 1000.0;  // before visibility culling
  double noise_sigma_m = 0.005;
  bool noise_along_normal = false;  // false: isotropic 3D noise of sigma per axis
  // Camera positions (scene local frame). Empty: an automatic flight plan,
  // a nadir grid flight_height_m above the scene top plus an oblique ring.
  std::vector<Eigen::Vector3d> cameras;
  double flight_height_m = 30.0;
  double max_view_angle_deg = 80.0;  // between the surface normal and the view ray
  double outlier_fraction = 0.0;     // floating points off the surfaces (SynthClass::kOutlier)
  bool colors = true;
  bool normals = false;
  bool part_ids = false;
  int threads = 0;
  Progress progress;
};

// The automatic flight plan for a scene (local frame).
std::vector<Eigen::Vector3d> AutomaticFlightPlan(const Scene& scene, double flight_height_m);

// Errors (kInvalidArgument, naming the option): density <= 0 or so high the
// scene would need more than 2e8 samples, negative or non-finite noise,
// non-finite cameras, a view angle outside (0, 90], flight height <= 0.
Result<ScanResult> SampleUav(const Scene& scene, const UavOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
