#include "core/fitting/section_circle_ransac.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

namespace asbuilt {
namespace {

Status Validate(std::span<const Eigen::Vector2d> points, std::span<const Eigen::Vector2d> normals,
                const Eigen::Vector2d& pick, const CircleRansacOptions& o) {
  auto bad = [](const char* what) { return MakeError(ErrorCode::kInvalidArgument, what); };
  if (!pick.allFinite()) return bad("circle ransac: pick not finite");
  if (!normals.empty() && normals.size() != points.size()) return bad("circle ransac: normals must match points");
  if (!(o.inlier_tolerance > 0) || !std::isfinite(o.inlier_tolerance)) return bad("inlier_tolerance: must be > 0");
  if (!(o.min_radius >= 0) || !(o.max_radius > o.min_radius) || !std::isfinite(o.max_radius))
    return bad("min_radius, max_radius: need 0 <= min < max, finite");
  if (!(o.normal_tolerance_deg > 0) || o.normal_tolerance_deg > 90) return bad("normal_tolerance_deg: must be in (0, 90]");
  if (o.iterations < 1 || o.iterations > 1000000) return bad("iterations: must be in 1..1000000");
  return Status::Ok();
}

// The circle through three points; nullopt when they are (nearly) collinear.
std::optional<Circle2> Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() * ac.squaredNorm();
  if (!(d * d > 1e-12 * scale)) return std::nullopt;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d centre_offset((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  return Circle2{a + centre_offset, centre_offset.norm()};
}

bool OnCircle(const Circle2& c, const Eigen::Vector2d& p, const Eigen::Vector2d* n, double tol, double min_cos,
              double* residual) {
  const Eigen::Vector2d d = p - c.centre;
  const double dist = d.norm();
  *residual = dist - c.radius;
  if (std::abs(*residual) > tol) return false;
  if (n == nullptr) return true;
  const double nn = n->norm();
  return nn > 0 && dist > 0 && std::abs(n->dot(d)) >= min_cos * nn * dist;
}

// The inliers of circle `c` connected to the pick along it: sorted by angle
// from the pick, the run around angle 0 with no gap above `gap` (radians).
// Returns their indices; `pick_angle` is the pick's angle around the centre.
std::vector<uint32_t> ArcThroughPick(const Circle2& c, std::span<const Eigen::Vector2d> pts,
                                     std::span<const Eigen::Vector2d> normals, const Eigen::Vector2d& pick,
                                     double tol, double min_cos, double gap) {
  std::vector<std::pair<double, uint32_t>> on;
  const double pick_angle = std::atan2(pick.y() - c.centre.y(), pick.x() - c.centre.x());
  for (size_t i = 0; i < pts.size(); ++i) {
    double e = 0.0;
    if (!OnCircle(c, pts[i], normals.empty() ? nullptr : &normals[i], tol, min_cos, &e)) continue;
    double a = std::atan2(pts[i].y() - c.centre.y(), pts[i].x() - c.centre.x()) - pick_angle;
    a = std::remainder(a, 2 * std::numbers::pi);
    on.emplace_back(a, static_cast<uint32_t>(i));
  }
  std::vector<uint32_t> out;
  if (on.empty()) return out;
  std::sort(on.begin(), on.end());
  // The pick sits at angle 0: grow from the points either side of it.
  const auto first_up = std::lower_bound(on.begin(), on.end(), std::make_pair(0.0, 0u));
  const size_t up = static_cast<size_t>(first_up - on.begin());
  size_t lo = up, hi = up;  // [lo, hi) is the run
  double edge = 0.0;
  while (hi < on.size() && on[hi].first - edge <= gap) edge = on[hi++].first;
  edge = 0.0;
  while (lo > 0 && edge - on[lo - 1].first <= gap) edge = on[--lo].first;
  for (size_t i = lo; i < hi; ++i) out.push_back(on[i].second);
  return out;
}

// MSAC cost over `members`: they pay their squared residual, every other
// point the tolerance^2.
double Cost(const Circle2& c, std::span<const Eigen::Vector2d> pts, std::span<const uint32_t> members, double tol) {
  double cost = static_cast<double>(pts.size() - members.size()) * tol * tol;
  for (const uint32_t i : members) cost += std::pow((pts[i] - c.centre).norm() - c.radius, 2);
  return cost;
}

// Angular extent of the members around the centre (the largest gap's complement).
double ArcDegrees(const Circle2& c, std::span<const Eigen::Vector2d> pts, std::span<const uint32_t> members) {
  std::vector<double> angles;
  for (const uint32_t i : members) angles.push_back(std::atan2(pts[i].y() - c.centre.y(), pts[i].x() - c.centre.x()));
  if (angles.size() < 2) return 0.0;
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * std::numbers::pi - angles.back();
  for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
  return (2 * std::numbers::pi - gap) * 180.0 / std::numbers::pi;
}

}  // namespace

Result<CircleRansac> FitCircleRansacThroughPick(std::span<const Eigen::Vector2d> points,
                                                std::span<const Eigen::Vector2d> normals,
                                                const Eigen::Vector2d& pick, const CircleRansacOptions& options) {
  if (Status s = Validate(points, normals, pick, options); !s.ok()) return s.error();
  if (points.size() < 3) return MakeError(ErrorCode::kDegenerate, "circle ransac: fewer than 3 points");
  for (const auto& p : points)
    if (!p.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "circle ransac: non-finite point");
  const double tol = options.inlier_tolerance;
  const double min_cos = std::cos(options.normal_tolerance_deg * std::numbers::pi / 180.0);
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<size_t> any(0, points.size() - 1);
  std::optional<Circle2> best;
  std::vector<uint32_t> best_members;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.iterations; ++it) {
    const size_t i = any(rng), j = any(rng);
    if (i == j) continue;
    auto c = Circumcircle(pick, points[i], points[j]);
    if (!c || c->radius < options.min_radius || c->radius > options.max_radius) continue;
    const double gap = options.connect_gap > 0 ? options.connect_gap / c->radius : 2 * std::numbers::pi;
    std::vector<uint32_t> members = ArcThroughPick(*c, points, normals, pick, tol, min_cos, gap);
    const double cost = Cost(*c, points, members, tol);
    if (cost < best_cost) best_cost = cost, best = c, best_members = std::move(members);
  }
  if (!best || best_members.size() < 3) return MakeError(ErrorCode::kDegenerate, "circle ransac: no circle through the pick");
  CircleRansac out;
  out.circle = *best;
  out.inliers = best_members.size();
  out.arc_deg = ArcDegrees(*best, points, best_members);
  out.inlier_indices = std::move(best_members);
  return out;
}

}  // namespace asbuilt
