// Solid (3D) procedural textures for the synthetic photos: the albedo of a
// surface point as a function of its position in the scene, so that every
// face, edge and cylinder is textured without texture coordinates, the
// texture is the same seen from every photo (what structure from motion
// needs), and nothing repeats: the noise lattice is hashed with 64-bit
// integers, not a 256-entry permutation table (which would repeat every
// 256 cells, 5 m at 2 cm cells, and give SIFT false matches).
//
// Looks by material: concrete (light grey, multi-octave mottling from 2 cm
// to 2 m, formwork-pour bands, stains, air-void pits and aggregate speckle),
// gravel ground (stones of 2-8 cm in a darker matrix, with patches of
// grass; a function of x and y only: for horizontal ground), rusty rebar, painted and plain surfaces (base colour with fine
// mottling).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace asbuilt::synth {

enum class SurfaceLook { kConcrete, kGravel, kRust, kPaint };

// concrete/plaster -> concrete, soil -> gravel, rebar_steel -> rust, else paint.
SurfaceLook LookForMaterial(std::string_view material_name);

// Gradient (Perlin) noise on the unit lattice, in about [-1, 1], 0 at the
// lattice points, C1 smooth.
double GradientNoise(const Eigen::Vector3d& p, uint64_t seed);
// Sum of `octaves` gradient noises, frequency x2 and amplitude x gain per
// octave, normalised to about [-1, 1]. p in units of the coarsest cell.
double FractalNoise(const Eigen::Vector3d& p, int octaves, double gain, uint64_t seed);
// Distance to the nearest of the random feature points (one per lattice
// cell), in cells: 0 at a point, ~0.5 typical. Gives pits and stones.
struct CellSample {
  double nearest = 0.0;   // F1
  double second = 0.0;    // F2
  uint64_t cell_hash = 0; // identifies the nearest feature point
};
CellSample CellNoise(const Eigen::Vector3d& p, uint64_t seed);

// The same on the plane (for the ground, which is horizontal: half the
// lattice corners, a third of the cells).
double GradientNoise2(const Eigen::Vector2d& p, uint64_t seed);
double FractalNoise2(const Eigen::Vector2d& p, int octaves, double gain, uint64_t seed);
CellSample CellNoise2(const Eigen::Vector2d& p, uint64_t seed);

// Linear-light albedo in [0, 1]^3 at local point p. `base` is the
// material's colour (linear), `normal` the surface normal (bands of
// formwork pours follow the vertical faces).
Eigen::Vector3d Albedo(SurfaceLook look, const Eigen::Vector3d& base, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& normal, uint64_t seed);

}  // namespace asbuilt::synth
