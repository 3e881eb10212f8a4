// A synthetic floor for the registration tests: structure boxes (floor and
// ceiling slabs, perimeter walls, an interior wall, columns on an irregular
// grid, beams) in an asymmetric layout at a georeferenced origin, design
// pipes below the slab, and a "scan" of it: the visible faces sampled at
// random with range noise, faces and parts missing (occlusion), clutter not
// in the design and as-built pipes with hangers shifted from their design,
// all seen in a scanner frame rotated and offset from the design's.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/bim/design_model.h"
#include "core/cloud/point_cloud.h"
#include "core/synth/rng.h"

namespace asbuilt::registration::testing {

inline const Eigen::Vector3d kGeoOrigin(500000.0, 4000000.0, 100.0);

using SceneRng = synth::Rng;  // seeded, the same on every platform

inline bim::StructuralElement MakeBox(bim::StructureKind kind, const Eigen::Vector3d& min_corner,
                                      const Eigen::Vector3d& max_corner) {
  bim::StructuralElement e;
  e.kind = kind;
  e.centre = kGeoOrigin + 0.5 * (min_corner + max_corner);
  e.half_extents = 0.5 * (max_corner - min_corner);
  return e;
}

inline bim::DesignComponent MakePipe(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  bim::DesignComponent c;
  c.kind = bim::DesignKind::kPipeSegment;
  c.section.shape = bim::SectionShape::kRound;
  c.section.radius = radius;
  c.start = kGeoOrigin + a;
  c.end = kGeoOrigin + b;
  return c;
}

// 14 x 9 m, soffit at 3.5 m.
inline bim::DesignModel MakeFloorDesign() {
  using K = bim::StructureKind;
  using V = Eigen::Vector3d;
  bim::DesignModel d;
  d.schema = "IFC4";
  d.structure = {
      MakeBox(K::kSlab, V(-0.2, -0.2, -0.25), V(14.2, 9.2, 0.0)),
      MakeBox(K::kSlab, V(-0.2, -0.2, 3.5), V(14.2, 9.2, 3.75)),
      MakeBox(K::kWall, V(-0.2, -0.2, 0.0), V(0.0, 9.2, 3.5)),
      MakeBox(K::kWall, V(14.0, -0.2, 0.0), V(14.2, 9.2, 3.5)),
      MakeBox(K::kWall, V(0.0, -0.2, 0.0), V(14.0, 0.0, 3.5)),
      MakeBox(K::kWall, V(0.0, 9.0, 0.0), V(14.0, 9.2, 3.5)),
      MakeBox(K::kWall, V(4.4, 5.5, 0.0), V(4.55, 9.0, 3.5)),     // interior wall, partial
      MakeBox(K::kWall, V(9.0, 0.0, 0.0), V(9.15, 2.2, 3.5)),     // a stub wall
      MakeBox(K::kColumn, V(2.8, 2.8, 0.0), V(3.2, 3.2, 3.5)),
      MakeBox(K::kColumn, V(7.8, 3.1, 0.0), V(8.2, 3.5, 3.5)),
      MakeBox(K::kColumn, V(11.3, 2.6, 0.0), V(11.7, 3.0, 3.5)),
      MakeBox(K::kColumn, V(7.8, 6.4, 0.0), V(8.25, 6.85, 3.5)),
      MakeBox(K::kColumn, V(12.1, 6.9, 0.0), V(12.4, 7.2, 3.5)),
      MakeBox(K::kBeam, V(3.2, 2.85, 3.0), V(7.8, 3.15, 3.5)),
      MakeBox(K::kBeam, V(7.85, 3.5, 3.05), V(8.15, 6.4, 3.5)),
      MakeBox(K::kBeam, V(8.2, 2.7, 3.1), V(11.3, 2.9, 3.5)),
  };
  d.components = {
      MakePipe(V(0.5, 1.2, 3.1), V(13.5, 1.2, 3.1), 0.08),
      MakePipe(V(0.5, 1.7, 3.0), V(6.5, 1.7, 3.0), 0.05),
      MakePipe(V(6.5, 1.7, 3.0), V(6.5, 8.5, 3.0), 0.05),
      MakePipe(V(1.0, 4.5, 2.9), V(13.0, 4.5, 2.9), 0.11),
      MakePipe(V(10.0, 5.0, 3.2), V(10.0, 8.5, 3.2), 0.04),
  };
  return d;
}

struct ScanSceneOptions {
  double yaw_deg = 17.0;
  Eigen::Vector3d offset = Eigen::Vector3d(3.2, -1.7, 0.4);
  double density = 400.0;  // points per m^2 on visible surfaces
  double noise = 0.0025;   // m, along the surface normal
  uint64_t seed = 7;
};

struct ScanScene {
  bim::DesignModel design;
  PointCloud scan;
  Eigen::Isometry3d scan_to_design = Eigen::Isometry3d::Identity();
};

// Random points on one face of an axis-aligned box given by corners (local).
inline void SampleFace(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int axis, bool positive, double density,
                       double noise, SceneRng& rng, std::vector<Eigen::Vector3d>& out) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const double area = (hi[b] - lo[b]) * (hi[c] - lo[c]);
  const uint64_t n = rng.StochasticRound(area * density);
  for (uint64_t i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    p[axis] = (positive ? hi[axis] : lo[axis]) + (positive ? 1.0 : -1.0) * rng.Normal(0.0, noise);
    p[b] = rng.Uniform(lo[b], hi[b]);
    p[c] = rng.Uniform(lo[c], hi[c]);
    out.push_back(p);
  }
}

// A face is seen when it faces the room (its outward normal points into the
// interior 0..14 x 0..9 x 0..3.5) -- an approximation of visibility that
// drops the slabs' far sides, the walls' outsides and faces in contact.
inline bool FaceSeen(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int axis, bool positive) {
  Eigen::Vector3d centre = 0.5 * (lo + hi);
  centre[axis] = positive ? hi[axis] + 0.01 : lo[axis] - 0.01;
  return centre.x() > 0.0 && centre.x() < 14.0 && centre.y() > 0.0 && centre.y() < 9.0 && centre.z() > 0.0 &&
         centre.z() < 3.5;
}

inline void SampleCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, double density,
                           double noise, SceneRng& rng, std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector3d d = (b - a).normalized();
  Eigen::Vector3d u = d.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitX();
  u.normalize();
  const Eigen::Vector3d v = d.cross(u);
  const uint64_t n = rng.StochasticRound(density * 2.0 * std::numbers::pi * radius * (b - a).norm() * 0.6);
  for (uint64_t i = 0; i < n; ++i) {
    const double t = rng.Uniform(0.0, (b - a).norm());
    // The lower 60 % of the mantle (v points down for a horizontal run): what a scanner below sees.
    const double angle = rng.Uniform(-0.1 * std::numbers::pi, 1.1 * std::numbers::pi);
    const Eigen::Vector3d radial = std::cos(angle) * u + std::sin(angle) * v;
    out.push_back(a + t * d + (radius + rng.Normal(0.0, noise)) * radial);
  }
}

inline bool Occluded(const Eigen::Vector3d& p) {
  // Shadows and missing parts: two holes in the ceiling, one on a wall, a column's back face.
  const Eigen::Vector3d holes[] = {{5.0, 6.0, 3.5}, {11.0, 1.5, 3.5}, {14.0, 4.0, 1.5}};
  for (const Eigen::Vector3d& h : holes) {
    if ((p - h).norm() < 1.2) return true;
  }
  return p.x() > 11.69 && p.x() < 11.71 && p.y() > 2.6 && p.y() < 3.0;
}

inline ScanScene MakeScanScene(const ScanSceneOptions& options = {}) {
  ScanScene scene;
  scene.design = MakeFloorDesign();
  SceneRng rng(options.seed);
  std::vector<Eigen::Vector3d> points;  // design frame, relative to kGeoOrigin
  for (const bim::StructuralElement& e : scene.design.structure) {
    const Eigen::Vector3d lo = e.centre - kGeoOrigin - e.half_extents;
    const Eigen::Vector3d hi = e.centre - kGeoOrigin + e.half_extents;
    for (int face = 0; face < 6; ++face) {
      if (FaceSeen(lo, hi, face / 2, face % 2 == 1)) {
        SampleFace(lo, hi, face / 2, face % 2 == 1, options.density, options.noise, rng, points);
      }
    }
  }
  // Clutter: cabinets and crates on the floor, not in the design.
  const Eigen::Vector3d clutter[][2] = {{{1.0, 7.0, 0.0}, {2.2, 7.6, 1.8}},
                                        {{9.5, 7.5, 0.0}, {10.3, 8.3, 0.9}},
                                        {{5.5, 0.5, 0.0}, {6.1, 1.0, 1.1}}};
  for (const auto& box : clutter) {
    for (int face = 0; face < 6; ++face) {
      if (face != 4) SampleFace(box[0], box[1], face / 2, face % 2 == 1, options.density, options.noise, rng, points);
    }
  }
  // As-built pipes: the design's, shifted 4-12 cm, with hangers to the slab.
  const Eigen::Vector3d shifts[] = {{0.0, 0.06, -0.02}, {0.0, -0.04, 0.0}, {0.08, 0.0, 0.03},
                                    {0.0, 0.12, 0.0}, {-0.05, 0.0, -0.04}};
  for (size_t i = 0; i < scene.design.components.size(); ++i) {
    const bim::DesignComponent& c = scene.design.components[i];
    const Eigen::Vector3d a = c.start - kGeoOrigin + shifts[i];
    const Eigen::Vector3d b = c.end - kGeoOrigin + shifts[i];
    SampleCylinder(a, b, c.section.radius, options.density * 2.0, options.noise, rng, points);
    for (double t = 0.1; t < 1.0; t += 0.25) {
      const Eigen::Vector3d top = a + t * (b - a);
      SampleCylinder(top + Eigen::Vector3d(0, 0, c.section.radius), Eigen::Vector3d(top.x(), top.y(), 3.49), 0.008,
                     options.density * 4.0, options.noise, rng, points);
    }
  }
  // The scanner frame: scan_to_design rotates by yaw about the floor's
  // centre and offsets; scan = scan_to_design^-1 * design.
  const Eigen::Vector3d centre = kGeoOrigin + Eigen::Vector3d(7.0, 4.5, 1.75);
  scene.scan_to_design = Eigen::Translation3d(centre + options.offset) *
                         Eigen::AngleAxisd(options.yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()) *
                         Eigen::Translation3d(-centre);
  const Eigen::Isometry3d design_to_scan = scene.scan_to_design.inverse();
  scene.scan = PointCloud(Eigen::Vector3d(499990.0, 4000010.0, 100.0));
  for (const Eigen::Vector3d& p : points) {
    if (!Occluded(p)) scene.scan.AddGlobal(design_to_scan * (kGeoOrigin + p));
  }
  return scene;
}

// Rotation angle (deg) between two transforms and the displacement (m) of
// `at` (a global scan point) between them.
inline double AngleErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180.0 / std::numbers::pi;
}
inline double DisplacementAt(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const Eigen::Vector3d& at) {
  return (a * at - b * at).norm();
}
// The largest displacement over the corners of `bounds` (rotation error included).
inline double WorstDisplacement(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const Bounds3d& bounds) {
  double worst = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? bounds.max.x() : bounds.min.x(), (corner & 2) ? bounds.max.y() : bounds.min.y(),
                            (corner & 4) ? bounds.max.z() : bounds.min.z());
    worst = std::max(worst, DisplacementAt(a, b, p));
  }
  return worst;
}

}  // namespace asbuilt::registration::testing
