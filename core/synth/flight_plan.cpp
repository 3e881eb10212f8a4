#include "core/synth/flight_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/synth/scene.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr int kMaxPhotos = 100000;

Error Bad(const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, what); }

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double Area(const std::vector<Vector2d>& ring) {
  double twice = 0.0;
  for (size_t i = 0; i < ring.size(); ++i) twice += Cross(ring[i], ring[(i + 1) % ring.size()]);
  return 0.5 * twice;
}

std::vector<Vector2d> CounterClockwise(std::vector<Vector2d> ring) {
  if (Area(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

// Sutherland-Hodgman: the part of `subject` left of the directed line a -> b.
std::vector<Vector2d> ClipByEdge(const std::vector<Vector2d>& subject, const Vector2d& a, const Vector2d& b) {
  std::vector<Vector2d> out;
  const Vector2d edge = b - a;
  for (size_t i = 0; i < subject.size(); ++i) {
    const Vector2d& p = subject[i];
    const Vector2d& q = subject[(i + 1) % subject.size()];
    const double sp = Cross(edge, p - a), sq = Cross(edge, q - a);
    if (sp >= 0.0) out.push_back(p);
    if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
  }
  return out;
}

std::vector<Vector2d> Shifted(const std::vector<Vector2d>& ring, const Vector2d& by) {
  std::vector<Vector2d> out = ring;
  for (Vector2d& p : out) p += by;
  return out;
}

// The shift along `direction` at which a footprint overlaps its shifted
// copy by `overlap` (overlap falls monotonically with the shift).
double SpacingFor(const std::vector<Vector2d>& footprint, const Vector2d& direction, double overlap) {
  double lo = 0.0, hi = 0.0;
  for (const Vector2d& p : footprint) {
    for (const Vector2d& q : footprint) hi = std::max(hi, (p - q).dot(direction));
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (FootprintOverlap(footprint, Shifted(footprint, mid * direction)) > overlap) lo = mid; else hi = mid;
  }
  return lo;
}

// Evenly spaced stations covering [a, b] no further apart than `spacing`.
std::vector<double> Stations(double a, double b, double spacing) {
  const double length = b - a;
  const int intervals = length <= 0.0 ? 0 : static_cast<int>(std::ceil(length / spacing - 1e-9));
  std::vector<double> out;
  if (intervals == 0) return {0.5 * (a + b)};
  for (int i = 0; i <= intervals; ++i) out.push_back(a + length * i / intervals);
  return out;
}

Status ValidateGrid(const GridOptions& o) {
  if (o.area.isEmpty() || !o.area.min().allFinite() || !o.area.max().allFinite()) {
    return Bad("grid plan: area must be a finite, non-empty box");
  }
  if (!std::isfinite(o.reference_z)) return Bad("grid plan: reference_z must be finite");
  if (!std::isfinite(o.height_m) || o.height_m <= 0.0) return Bad("grid plan: height_m must be positive");
  if (!(o.forward_overlap >= 0.0 && o.forward_overlap <= 0.95)) return Bad("grid plan: forward_overlap must be in [0, 0.95]");
  if (!(o.side_overlap >= 0.0 && o.side_overlap <= 0.95)) return Bad("grid plan: side_overlap must be in [0, 0.95]");
  if (!(o.pitch_deg >= -90.0 && o.pitch_deg <= -30.0)) return Bad("grid plan: pitch_deg must be in [-90, -30]");
  return Status::Ok();
}

OrbitOptions SubjectOrbit(const Eigen::AlignedBox3d& subject, const SubjectPlanOptions& o, double distance) {
  const double pitch = o.orbit_pitch_deg * std::numbers::pi / 180.0;
  OrbitOptions orbit;
  orbit.target = subject.center();
  orbit.radius_m = distance * std::cos(pitch);
  orbit.height_m = -distance * std::sin(pitch);
  orbit.count = o.orbit_count;
  return orbit;
}

// The orbit distance at which every corner of the subject's box is inside
// every orbit photo with a 4 % border: from a first guess (the horizontal
// diagonal over 70 % of the width, at least 3x the height and 5 m), grown
// by 5 % steps.
double FramingDistance(const Eigen::AlignedBox3d& subject, const SubjectPlanOptions& o, const CameraIntrinsics& k) {
  const Vector3d size = subject.sizes();
  const double half_tan = 0.5 * k.width / k.fx;
  double distance = std::max({std::hypot(size.x(), size.y()) / (1.4 * half_tan), 3.0 * size.z(), 5.0});
  const Eigen::AlignedBox2d inner(Vector2d(0.04 * k.width, 0.04 * k.height), Vector2d(0.96 * k.width, 0.96 * k.height));
  for (int step = 0; step < 60; ++step, distance *= 1.05) {
    auto plan = OrbitPlan(SubjectOrbit(subject, o, distance));
    if (!plan.ok()) break;
    bool framed = true;
    for (const FlightPose& pose : plan->poses) {
      const PinholeCamera camera{k, PoseFromYawPitchRoll(pose.centre, pose.yaw_deg, pose.pitch_deg)};
      for (int c = 0; c < 8 && framed; ++c) {
        const auto uv = camera.Project(subject.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
        framed = uv.has_value() && inner.contains(*uv);
      }
    }
    if (framed) break;
  }
  return distance;
}

}  // namespace

Result<FlightPlan> OrbitPlan(const OrbitOptions& o) {
  if (!o.target.allFinite()) return Bad("orbit plan: target must be finite");
  if (!std::isfinite(o.radius_m) || o.radius_m <= 0.0) return Bad("orbit plan: radius_m must be positive");
  if (!std::isfinite(o.height_m) || o.height_m <= 0.0) return Bad("orbit plan: height_m must be positive");
  if (o.count < 1 || o.count > kMaxPhotos) return Bad("orbit plan: count must be in [1, 100000]");
  if (!std::isfinite(o.start_angle_deg)) return Bad("orbit plan: start_angle_deg must be finite");
  FlightPlan plan;
  for (int i = 0; i < o.count; ++i) {
    const double angle = (o.start_angle_deg + 360.0 * i / o.count) * std::numbers::pi / 180.0;
    FlightPose pose;
    pose.centre = o.target + Vector3d(o.radius_m * std::cos(angle), o.radius_m * std::sin(angle), o.height_m);
    auto look = LookAt(pose.centre, o.target);
    if (!look.ok()) return look.error();
    pose.yaw_deg = look->yaw_deg;
    pose.pitch_deg = look->pitch_deg;
    pose.leg = o.leg;
    plan.poses.push_back(pose);
  }
  return plan;
}

Result<FlightPlan> GridPlan(const GridOptions& o, const UavCameraOptions& camera_options) {
  if (Status s = ValidateGrid(o); !s.ok()) return s.error();
  auto intrinsics = IntrinsicsFor(camera_options);
  if (!intrinsics.ok()) return intrinsics.error();
  const double z = o.reference_z + o.height_m;
  const double eastbound_yaw = o.yaw_follows_heading ? 90.0 : 0.0;
  const PinholeCamera probe{*intrinsics, PoseFromYawPitchRoll(Vector3d(0.0, 0.0, z), eastbound_yaw, o.pitch_deg)};
  auto footprint = FootprintOnPlane(probe, o.reference_z);
  if (!footprint.ok()) return footprint.error();
  const double along = SpacingFor(*footprint, Vector2d::UnitX(), o.forward_overlap);
  const double across = SpacingFor(*footprint, Vector2d::UnitY(), o.side_overlap);
  if (!(along > 0.0) || !(across > 0.0)) return Bad("grid plan: the footprint has no extent");
  const std::vector<double> xs = Stations(o.area.min().x(), o.area.max().x(), along);
  const std::vector<double> ys = Stations(o.area.min().y(), o.area.max().y(), across);
  if (static_cast<double>(xs.size()) * static_cast<double>(ys.size()) > kMaxPhotos) {
    return Bad("grid plan: " + std::to_string(xs.size() * ys.size()) + " photos, more than 100000");
  }
  FlightPlan plan;
  for (size_t line = 0; line < ys.size(); ++line) {
    const bool eastbound = line % 2 == 0;  // lawnmower: every other line flown back
    for (size_t i = 0; i < xs.size(); ++i) {
      FlightPose pose;
      pose.centre = Vector3d(xs[eastbound ? i : xs.size() - 1 - i], ys[line], z);
      pose.yaw_deg = o.yaw_follows_heading ? (eastbound ? 90.0 : 270.0) : 0.0;
      pose.pitch_deg = o.pitch_deg;
      pose.leg = o.leg + " line " + std::to_string(line + 1);
      plan.poses.push_back(pose);
    }
  }
  return plan;
}

FlightPlan CombinePlans(const std::vector<FlightPlan>& plans) {
  FlightPlan out;
  for (const FlightPlan& p : plans) out.poses.insert(out.poses.end(), p.poses.begin(), p.poses.end());
  return out;
}

Result<std::vector<Vector2d>> FootprintOnPlane(const PinholeCamera& camera, double plane_z) {
  const double w = camera.intrinsics.width, h = camera.intrinsics.height;
  std::vector<Vector2d> corners;
  for (const Vector2d& uv : {Vector2d(0, 0), Vector2d(w, 0), Vector2d(w, h), Vector2d(0, h)}) {
    const Ray ray = camera.PixelRay(uv.x(), uv.y());
    const double t = (plane_z - ray.origin.z()) / ray.direction.z();
    if (!(t > 0.0) || !std::isfinite(t)) {
      return MakeError(ErrorCode::kDegenerate, "footprint: an image corner does not look at the plane z = " +
                                                   std::to_string(plane_z));
    }
    const Vector3d p = ray.At(t);
    corners.emplace_back(p.x(), p.y());
  }
  return corners;
}

double FootprintOverlap(const std::vector<Vector2d>& a, const std::vector<Vector2d>& b) {
  if (a.size() < 3 || b.size() < 3) return 0.0;
  const double area_a = std::abs(Area(a));
  if (!(area_a > 0.0)) return 0.0;
  std::vector<Vector2d> clipped = CounterClockwise(a);
  const std::vector<Vector2d> clip = CounterClockwise(b);
  for (size_t i = 0; i < clip.size() && clipped.size() >= 3; ++i) {
    clipped = ClipByEdge(clipped, clip[i], clip[(i + 1) % clip.size()]);
  }
  return clipped.size() < 3 ? 0.0 : std::abs(Area(clipped)) / area_a;
}

Result<FlightPlan> PlanAroundSubject(const Scene& scene, const SubjectPlanOptions& o, const UavCameraOptions& camera) {
  if (!(o.orbit_pitch_deg >= -85.0 && o.orbit_pitch_deg <= -10.0)) {
    return Bad("subject plan: orbit_pitch_deg must be in [-85, -10]");
  }
  if (!(o.distance_scale > 0.0 && o.distance_scale <= 100.0)) return Bad("subject plan: distance_scale must be in (0, 100]");
  if (!(o.grid_margin_m >= 0.0) || !std::isfinite(o.grid_margin_m)) return Bad("subject plan: grid_margin_m must be >= 0");
  auto intrinsics = IntrinsicsFor(camera);
  if (!intrinsics.ok()) return intrinsics.error();
  const Eigen::AlignedBox3d subject = SubjectBounds(scene);
  if (subject.isEmpty()) return Bad("subject plan: the scene is empty");
  const double distance = o.distance_scale * FramingDistance(subject, o, *intrinsics);
  std::vector<FlightPlan> parts;
  if (o.kind != PlanKind::kGrid) {
    auto plan = OrbitPlan(SubjectOrbit(subject, o, distance));
    if (!plan.ok()) return plan.error();
    parts.push_back(std::move(plan).value());
  }
  if (o.kind != PlanKind::kOrbit) {
    GridOptions grid;
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(o.grid_margin_m);
    grid.area = Eigen::AlignedBox2d(subject.min().head<2>() - margin, subject.max().head<2>() + margin);
    grid.reference_z = subject.max().z();
    grid.height_m = distance;
    grid.forward_overlap = o.forward_overlap;
    grid.side_overlap = o.side_overlap;
    auto plan = GridPlan(grid, camera);
    if (!plan.ok()) return plan.error();
    parts.push_back(std::move(plan).value());
  }
  return CombinePlans(parts);
}

Eigen::AlignedBox3d SubjectBounds(const Scene& scene) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const SceneObject& object : scene.objects()) {
    const ObjectType type = object.truth.type;
    if (type == ObjectType::kGround || type == ObjectType::kFloor || type == ObjectType::kClutter) continue;
    if (object.truth.bounds.empty()) continue;
    box.extend(object.truth.bounds.min);
    box.extend(object.truth.bounds.max);
  }
  return box.isEmpty() ? scene.bounds() : box;
}

}  // namespace asbuilt::synth
