// Candidate shapes from the minimal sets of the efficient RANSAC (Schnabel,
// Wahl and Klein 2007, "Efficient RANSAC for point-cloud shape detection",
// sec. 4): a cylinder from two oriented points, a plane from three points,
// and the counter-based random generator the detection draws them with.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "core/fitting/cylinder.h"

namespace asbuilt {

// The plane normal . x + offset = 0, unit normal (its sign is arbitrary).
struct AutoPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double SignedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

// The cylinder two oriented points lie on: the axis runs along n1 x n2 (both
// normals are radial, so both are perpendicular to the axis), through the
// point where the two normal lines meet once projected along the axis; the
// radius is the mean of the two points' distances from it. nullopt when the
// normals are within min_normal_angle_deg of parallel (points along one
// generator or on a plane: the axis is undetermined) or the two distances
// differ by more than max_radius_mismatch_m (the points are not on one
// circular section). Normals need not be unit or consistently oriented.
std::optional<Cylinder> CylinderFromOrientedPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                                   const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                                                   double min_normal_angle_deg, double max_radius_mismatch_m);

// The plane through three points; nullopt when they are (nearly) collinear.
std::optional<AutoPlane> PlaneFromPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                         const Eigen::Vector3d& p3);

// Angle between a point's normal and a reference direction, ignoring the
// normal's sign, in degrees; 90 for a zero or non-finite normal.
double UnorientedAngleDeg(const Eigen::Vector3d& normal, const Eigen::Vector3d& reference);

// SplitMix64 over (seed, stream, counter): the k-th number of a stream
// depends on nothing else, so candidates drawn in parallel are the same for
// any thread count and on any platform (std:: distributions are not).
class SampleRng {
 public:
  SampleRng(uint64_t seed, uint64_t stream);
  uint64_t Next();
  double Uniform();             // [0, 1)
  uint32_t Below(uint32_t n);   // [0, n), n > 0
  Eigen::Vector3d InUnitBall();  // uniform in the unit ball

 private:
  uint64_t state_;
};

}  // namespace asbuilt
