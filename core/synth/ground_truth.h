// Ground truth of a synthetic scene: what every object is, exactly, in
// global coordinates (scene origin added), so tests and later issues can
// compare fitted pipes, planes and corners against it.
//
// Planes are n . x + d = 0 with unit n pointing out of the solid. Faces are
// identified per object by id (for prisms: 0 = start cap, 1 = end cap,
// 2 + i = side i of the section). Edges name their two faces, corners their
// three; `reentrant` marks concave edges/corners (interior angle > 180 deg),
// e.g. where a corbel meets the stem of a bent cap. See docs/synth.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/synth/object_type.h"

namespace asbuilt::synth {

struct CylinderTruth {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // centre of the start circle
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, start to end
  double radius = 0.0;
  double length = 0.0;
  std::string standard;  // catalog standard and nominal, "" when not a catalog size
  std::string nominal;
};

struct ElbowTruth {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();           // centre of the bend arc
  Eigen::Vector3d start_direction = Eigen::Vector3d::UnitX();  // unit, centre to the start point
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();     // unit, normal of the bend plane
  double bend_radius = 0.0;                                    // centre-line radius
  double tube_radius = 0.0;
  double angle_rad = 0.0;  // sweep from the start, right-handed about plane_normal
  Eigen::Vector3d start_point = Eigen::Vector3d::Zero();  // centre-line end points
  Eigen::Vector3d end_point = Eigen::Vector3d::Zero();
  std::string standard, nominal;
};

struct TeeTruth {
  CylinderTruth run;     // the straight-through part
  CylinderTruth branch;  // starts on the run axis
};

struct ReducerTruth {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // centre of the large (start) end
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double length = 0.0;
  double radius_start = 0.0, radius_end = 0.0;
  std::string standard, nominal_start, nominal_end;
};

struct FlangeTruth {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // centre of the start face
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double outer_radius = 0.0;
  double thickness = 0.0;
  double pipe_radius = 0.0;  // the bore: the pipe it is welded to
  double hub_radius = 0.0;   // weld-neck hub: from hub_radius at the disk to pipe_radius
  double hub_length = 0.0;   // on the side away from the mating face
  std::string standard, nominal;
};

// The extrusion a prism object was built from.
struct PrismTruth {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    // unit extrusion direction
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  // section x axis; v = axis x u
  double length = 0.0;
  std::vector<Eigen::Vector2d> section;  // counter-clockwise in (u, v)
};

struct FaceTruth {
  int id = 0;
  std::string name;  // "bottom", "top", "side_3", "start_cap"
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  bool on_ground = false;  // rests on the ground/floor: no scanner sees it
  std::vector<Eigen::Vector3d> vertices;
};

struct EdgeTruth {
  std::array<int, 2> faces = {0, 0};
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
  bool reentrant = false;
};

struct CornerTruth {
  std::array<int, 3> faces = {0, 0, 0};
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool reentrant = false;
};

struct ObjectTruth {
  int32_t id = 0;
  ObjectType type = ObjectType::kClutter;
  std::string name;
  std::string line;  // pipe line tag for pipes and fittings ("L-03"), else ""
  std::string material;
  Bounds3d bounds;
  std::vector<int32_t> connected_to;  // ids of objects it is joined to (pipe network)
  std::optional<CylinderTruth> cylinder;  // pipes, rebar
  std::optional<ElbowTruth> elbow;
  std::optional<TeeTruth> tee;
  std::optional<ReducerTruth> reducer;
  std::optional<FlangeTruth> flange;
  std::optional<PrismTruth> prism;
  std::vector<FaceTruth> faces;  // planar objects and prisms
  std::vector<EdgeTruth> edges;
  std::vector<CornerTruth> corners;
  uint64_t point_count = 0;  // points of this object in the generated cloud

  SynthClass label() const { return ClassOf(type); }
  const FaceTruth* Face(int face_id) const;
};

// How the cloud was acquired (kind "tls" or "uav"), for the record.
struct AcquisitionTruth {
  std::string kind;
  std::vector<Eigen::Vector3d> positions;  // stations or cameras, global
  double noise_sigma_m = 0.0;              // range noise (tls) or position noise (uav)
  uint64_t points = 0;
  uint64_t outlier_points = 0;      // SynthClass::kOutlier
  uint64_t mixed_pixel_points = 0;  // SynthClass::kMixedPixel
};

struct SceneTruth {
  std::string scene;  // "pipe-rack", "precast-yard"
  uint64_t seed = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double ground_z = 0.0;  // global height of the floor/ground plane
  std::vector<ObjectTruth> objects;
  std::optional<AcquisitionTruth> acquisition;

  const ObjectTruth* Object(int32_t id) const;
};

}  // namespace asbuilt::synth
