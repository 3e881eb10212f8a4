// UAV flight plans for the synthetic photo sets: where each photo is taken
// (scene local frame, x east, y north, z up) and where the gimbal points.
//
// * Orbit: `count` photos evenly around a circle about a target, all
//   looking at the target (oblique).
// * Grid (lawnmower): parallel flight lines over an area with a nadir (or
//   fixed-pitch) camera, photo and line spacing computed from the camera's
//   footprint on a reference plane so that consecutive photos overlap by at
//   least `forward_overlap` and neighbouring lines by `side_overlap`.
// * Combined: the poses of several plans, one after the other.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/synth/uav_camera.h"

namespace asbuilt::synth {

class Scene;

struct FlightPose {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // camera centre, local frame
  double yaw_deg = 0.0;    // clockwise from north (see PoseFromYawPitchRoll)
  double pitch_deg = -90.0;
  double roll_deg = 0.0;
  std::string leg;  // "orbit 1", "grid line 3": which part of the plan took it
};

struct FlightPlan {
  std::vector<FlightPose> poses;
};

struct OrbitOptions {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // looked at, local frame
  double radius_m = 20.0;   // horizontal distance from the target, > 0
  double height_m = 15.0;   // camera height above the target, > 0 (oblique: not straight down)
  int count = 24;           // photos, >= 1
  double start_angle_deg = 0.0;  // of the first photo, counter-clockwise from east
  std::string leg = "orbit";
};

struct GridOptions {
  Eigen::AlignedBox2d area;       // to cover (local x, y); footprints reach past it by half
  double reference_z = 0.0;       // plane the overlap is measured on (ground or the tops)
  double height_m = 25.0;         // camera height above reference_z, > 0
  double forward_overlap = 0.75;  // between consecutive photos on a line, [0, 0.95]
  double side_overlap = 0.70;     // between neighbouring lines, [0, 0.95]
  double pitch_deg = -90.0;       // -90 nadir; [-90, -30]
  // Flight lines run east-west (the image's width along the line) and the
  // camera yaw stays 0 (image top north); true turns the drone on every
  // line, yaw 90 / 270 (image height along the line).
  bool yaw_follows_heading = false;
  std::string leg = "grid";
};

// kInvalidArgument naming the option for radius/height <= 0, count < 1 or
// above 100000, non-finite values.
Result<FlightPlan> OrbitPlan(const OrbitOptions& options);
// kInvalidArgument for an empty or non-finite area, overlaps outside
// [0, 0.95], pitch outside [-90, -30], a height <= 0, a camera whose options
// are invalid, or a plan of more than 100000 photos.
Result<FlightPlan> GridPlan(const GridOptions& options, const UavCameraOptions& camera);
FlightPlan CombinePlans(const std::vector<FlightPlan>& plans);

// A plan framed on the scene's subject (SubjectBounds): an orbit around its
// centre at the distance where the subject's box just fits every photo
// (4 % border; at least 3x its height and 5 m), times distance_scale; a
// nadir grid over its
// footprint (plus margin) `distance` above its top with the overlaps
// measured on the top, or both.
enum class PlanKind { kOrbit, kGrid, kCombined };
struct SubjectPlanOptions {
  PlanKind kind = PlanKind::kOrbit;
  int orbit_count = 24;            // photos on the orbit
  double orbit_pitch_deg = -45.0;  // view angle of the orbit, [-85, -10]
  double distance_scale = 1.0;     // x the automatic distance, (0, 100]
  double forward_overlap = 0.75, side_overlap = 0.70;  // grid
  double grid_margin_m = 2.0;      // grid area beyond the subject's footprint, >= 0
};
Result<FlightPlan> PlanAroundSubject(const Scene& scene, const SubjectPlanOptions& options,
                                     const UavCameraOptions& camera);

// The corners (image corners, clockwise from the top-left) of the camera's
// view on the horizontal plane z = plane_z; kDegenerate when a corner ray
// does not reach the plane (the horizon is in the image).
Result<std::vector<Eigen::Vector2d>> FootprintOnPlane(const PinholeCamera& camera, double plane_z);
// Area of the intersection of two convex footprints divided by the area of
// the first (0 when either is degenerate).
double FootprintOverlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

// The box of the scene's objects other than the ground/floor and clutter
// (local frame); the whole scene's bounds when it has nothing else. Plans
// aim at it.
Eigen::AlignedBox3d SubjectBounds(const Scene& scene);

}  // namespace asbuilt::synth
