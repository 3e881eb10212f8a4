// The extraction step of the automatic cylinder detection
// (cylinder_detection.h): the state shared by the RANSAC loop (which points
// are still unclaimed, which may still seed candidates), gathering the
// points compatible with a shape, and turning a winning candidate into a
// refined cylinder or a plane, or rejecting it with a reason. Internal to
// core/fitting; split from cylinder_detection.cpp to keep both short.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/fitting/auto_primitives.h"
#include "core/fitting/cylinder.h"
#include "core/fitting/cylinder_refine.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

// The options of cylinder_detection.h with every derived value resolved.
struct DetectionSettings {
  double min_radius = 0.0, max_radius = 0.0;
  double distance = 0.0;      // compatibility distance threshold (m)
  double normal_deg = 20.0;
  double cos_normal = 0.0;    // cos(normal_deg)
  double cell = 0.0;          // connectivity bitmap cell (m)
  double min_length = 0.0;    // 0 = max(0.1 m, diameter)
  double min_arc_deg = 30.0;
  double max_bend_deg = 6.0;
  double noise = 0.0;         // measured (CloudScale)
  uint32_t min_inliers = 100;
};

enum PointFlag : uint8_t {
  kActive = 1,           // in the region, finite, with a normal
  kLive = 2,             // not claimed by an extracted shape
  kNoPlaneSeed = 4,      // a rejected plane covered it: draw no plane from it again
  kNoCylinderSeed = 8,   // a rejected cylinder covered it
};

struct DetectionContext {
  const PointCloud* cloud = nullptr;
  const KdTree* tree = nullptr;
  std::span<const Eigen::Vector3f> positions;
  std::span<const Eigen::Vector3f> normals;  // per cloud index (the cloud's or estimated)
  std::vector<uint8_t> flags;                // PointFlag bits per cloud index
  std::vector<uint32_t> live;                // live points, ascending (seeds are drawn from it)
  Eigen::AlignedBox3d box;                   // of the active points
  DetectionSettings settings;
  std::vector<uint32_t> stamp;               // de-duplication of ball queries
  uint32_t stamp_value = 0;

  bool Live(uint32_t i) const { return (flags[i] & kLive) != 0; }
  // Within `distance` of the surface with a normal within the threshold of radial.
  bool FitsCylinder(uint32_t i, const Cylinder& c, double distance) const;
  bool FitsPlane(uint32_t i, const AutoPlane& p, double distance) const;
  void Claim(std::span<const uint32_t> points);  // no longer live
  void Mark(std::span<const uint32_t> points, uint8_t flag);
  void CompactLive();
};

// Live points compatible with the cylinder (with `use_normals` false:
// within the distance only), ascending: ball queries along the axis inside
// the active box (no scan of the whole cloud).
std::vector<uint32_t> GatherNearCylinder(DetectionContext& ctx, const Cylinder& c, double distance,
                                         bool use_normals = true);
// Live points compatible with the plane, ascending (a scan of the live points).
std::vector<uint32_t> GatherNearPlane(const DetectionContext& ctx, const AutoPlane& plane, double distance);

struct Extraction {
  bool accepted = false;
  std::string reason;             // why not, when rejected
  std::vector<uint32_t> points;   // claimed (accepted) or to be marked (rejected)
  CylinderFit fit;                // cylinders: the refined fit over `points`
};

// A winning cylinder candidate seeded at point `seed`: refined on the
// points near the seed, then (three times at most) grown over the whole
// cloud along its axis, cut to its largest connected piece and refined
// again; then checked (StraightPipeProblem). The last fit gates on the
// distance alone: PCA normals of a small pipe lean towards the middle of
// its seen arc, so a normal gate would keep only the middle, and a radius
// from a narrow arc is poorly determined (measured: median error 0.55 mm
// with the normal gate, arcs of 50-110 deg).
Extraction ExtractCylinder(DetectionContext& ctx, const Cylinder& candidate, uint32_t seed);
// A winning plane candidate seeded at `seed` with an estimated `score`:
// first checked on its connected piece within 0.5 m of the seed (cheap:
// most losing candidates are scattered points or a strip of a pipe), then
// refitted to that piece, then its largest connected piece over the cloud; accepted when
// it has min_inliers points, is at least 10 cm wide and does not curve (a
// strip along a large pipe fits a tangent plane).
Extraction ExtractPlane(DetectionContext& ctx, const AutoPlane& candidate, uint32_t seed, double score);

// Why a refined cylinder is not a straight pipe, or "" when it is: radius
// out of range, too few inliers, too short, too little of the circumference
// seen, the axis bending along it (first and last thirds' Gauss-map axes,
// an elbow) or the radius changing along it (a reducer).
std::string StraightPipeProblem(const DetectionContext& ctx, const CylinderFit& fit);

// The extent [min, max] of the points' axis parameters.
std::pair<double, double> AxialExtent(std::span<const Eigen::Vector3f> positions, std::span<const uint32_t> points,
                                      const Cylinder& c);

}  // namespace asbuilt
