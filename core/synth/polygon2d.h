// Plane-polygon helpers shared by the polygon and prism primitives. A
// polygon is a closed ring of vertices (no repeated last vertex), simple
// (no self-intersection) but possibly non-convex.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

namespace asbuilt::synth {

using Ring2d = std::vector<Eigen::Vector2d>;

// Positive for counter-clockwise rings.
double SignedArea(std::span<const Eigen::Vector2d> ring);
// Crossing-number test; points on the boundary may fall either way.
bool RingContains(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p);
double DistanceToRingBoundary(std::span<const Eigen::Vector2d> ring, const Eigen::Vector2d& p);
double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
// Empty when the ring is a valid simple polygon with non-zero area, else the
// reason ("fewer than 3 vertices", "edges 1 and 3 cross", ...).
std::string RingProblem(std::span<const Eigen::Vector2d> ring);
// Ear clipping of a simple counter-clockwise ring: index triples, CCW.
std::vector<std::array<int, 3>> TriangulateRing(std::span<const Eigen::Vector2d> ring);
// True when vertex i of a CCW ring is reflex (interior angle > 180 degrees).
bool IsReflexVertex(std::span<const Eigen::Vector2d> ring, size_t i);

}  // namespace asbuilt::synth
