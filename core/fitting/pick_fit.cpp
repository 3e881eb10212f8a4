#include "core/fitting/pick_fit.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "core/fitting/axis_refinement.h"
#include "core/fitting/local_surface.h"
#include "core/fitting/section_circle.h"
#include "core/fitting/section_circle_ransac.h"
#include "core/fitting/surface_classification.h"

namespace asbuilt {
namespace {

// The largest section radius taken for a pipe (NPS 48 is 0.61 m); a larger
// circle through a pick is a flat surface's.
constexpr double kMaxPipeRadius = 0.8;
// Fewer section inliers than this say nothing about a circle (a sliver of an
// elbow's flank fitted 57 mm for a 44 mm tube on 11 points).
constexpr size_t kMinSectionPoints = 20;

Status ValidateParams(const PickFitParams& p) {
  auto bad = [](const char* field, const char* why) { return MakeError(ErrorCode::kInvalidArgument, std::string(field) + ": " + why); };
  if (!(p.neighborhood_radius >= 0) || !std::isfinite(p.neighborhood_radius)) return bad("neighborhood_radius", "must be >= 0");
  if (!(p.band_width >= 0) || !std::isfinite(p.band_width)) return bad("band_width", "must be >= 0");
  if (p.max_axis_iterations < 0 || p.max_axis_iterations > 1000) return bad("max_axis_iterations", "must be in 0..1000");
  if (!(p.axis_convergence_deg >= 0) || p.axis_convergence_deg > 10) return bad("axis_convergence_deg", "must be in [0, 10]");
  if (!(p.robust_loss_scale >= 0) || !std::isfinite(p.robust_loss_scale)) return bad("robust_loss_scale", "must be >= 0");
  if (p.rounds < 1 || p.rounds > 20) return bad("rounds", "must be in 1..20");
  return Status::Ok();
}

// The Gauss-map axis of the normals of the points in the slab of half
// width `half` at axial position t of `c`, near its surface; nullopt when
// fewer than 30 points with normals are there.
std::optional<Eigen::Vector3d> SlabAxis(const PointCloud& cloud, const KdTree& tree, const Cylinder& c, double t,
                                        double half, double near_surface) {
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  tree.Radius(AxisPoint(c, t).cast<float>(), static_cast<float>(std::hypot(c.radius + near_surface, half)), idx, d2);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int used = 0;
  for (const uint32_t i : idx) {
    const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
    if (std::abs(AxisParameter(c, p) - t) > half || std::abs(SignedSurfaceDistance(c, p)) > near_surface) continue;
    const Eigen::Vector3d n = cloud.normals()[i].cast<double>();
    if (!n.allFinite() || !(n.norm() > 0.5)) continue;
    m += n.normalized() * n.normalized().transpose();
    ++used;
  }
  if (used < 30) return std::nullopt;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvectors().col(0);
}

// A straight pipe has the same axis and circle one radius up and down the
// axis; an elbow seen on its flank (where one curvature vanishes locally)
// does not. With normals: the Gauss-map axes of the two end slabs, which
// an elbow of bend radius R turns by ~2 offset / R (~40 degrees for a
// long-radius elbow) and a straight pipe by the normals' noise (a few
// degrees on a short arc); the section centres of a short arc are too
// noisy for this. Without normals: the section centres, which leave the
// axis by ~ t^2 / (2 R). Returns false only on evidence of a bent axis.
constexpr double kMaxEndAxisTurnDeg = 10.0;

bool SectionsAgreeAlongAxis(const PointCloud& cloud, const KdTree& tree, const Cylinder& c, double band_width,
                            double loss) {
  const double offset = std::max(c.radius, band_width);
  if (cloud.has_normals()) {
    const auto a = SlabAxis(cloud, tree, c, -offset, 0.5 * band_width, 6 * loss);
    const auto b = SlabAxis(cloud, tree, c, offset, 0.5 * band_width, 6 * loss);
    if (a && b) return AxisAngleDeg(*a, *b) <= kMaxEndAxisTurnDeg;
    // One end unseen (past the end of a short elbow, in a shadow): the centres decide.
  }
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  for (const double t : {-offset, offset}) {
    const Eigen::Vector3d centre = AxisPoint(c, t);
    tree.Radius(centre.cast<float>(), static_cast<float>(std::hypot(c.radius + 3 * loss, 0.5 * band_width)), idx, d2);
    const SectionFrame frame = SectionFrame::Make(centre, c.direction);
    std::vector<Eigen::Vector2d> section;
    for (const uint32_t i : idx) {
      const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
      if (std::abs(AxisParameter(c, p) - t) <= 0.5 * band_width && std::abs(SignedSurfaceDistance(c, p)) <= 6 * loss)
        section.push_back(frame.Project(p));
    }
    if (section.size() < 30) continue;
    auto start = FitCircleAlgebraic(section);
    if (!start.ok()) continue;
    CircleRefineOptions o;
    o.loss_scale = loss;
    auto circle = RefineCircleCeres(section, Circle2{Eigen::Vector2d::Zero(), c.radius}, o);
    if (!circle.ok()) continue;
    if (circle->circle.centre.norm() > 2 * loss + 0.05 * c.radius) return false;
  }
  return true;
}

// The Gauss map of the prepared normals around the pick: on a cylinder the
// normals span a great circle (two large eigenvalues of sum n n^T, the axis
// the third), on a plane they collapse to a point (one). Used when the
// quadric cannot tell (a thin pipe at the scan's resolution limit: its
// curvature is not significant over the few points a fair patch holds, or
// a neighbour in the patch made it unfair), so the section circle decides.
struct GaussMapAxis {
  bool planar = true;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

GaussMapAxis NeighbourhoodAxis(const KdTree& tree, std::span<const Eigen::Vector3f> normals, const Eigen::Vector3d& pick,
                               double radius) {
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  tree.RadiusKnn(pick.cast<float>(), static_cast<float>(radius), 2000, idx, d2);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int used = 0;
  for (const uint32_t i : idx) {
    const Eigen::Vector3d n = normals[i].cast<double>();
    if (!n.allFinite() || !(n.norm() > 0.5)) continue;
    m += n.normalized() * n.normalized().transpose();
    ++used;
  }
  GaussMapAxis out;
  if (used < 10) return out;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  // A normal spread of ~15 degrees around the axis (ratio 0.02) is beyond
  // what the normals' own noise gives on a plane.
  out.planar = !(ev[1] > 0.02 * ev[2]);
  out.axis = eig.eigenvectors().col(0);
  return out;
}

// The band points' normals in the section plane, for the circle's
// hypothesis test: zero where a point has none or it leans along the axis.
std::vector<Eigen::Vector2d> SectionNormals(std::span<const Eigen::Vector3f> normals, std::span<const uint32_t> band,
                                            const SectionFrame& frame) {
  std::vector<Eigen::Vector2d> out;
  if (normals.empty()) return out;
  out.reserve(band.size());
  for (const uint32_t i : band) {
    const Eigen::Vector3d n = normals[i].cast<double>();
    const Eigen::Vector2d q(n.dot(frame.u), n.dot(frame.v));
    out.push_back(n.allFinite() && q.norm() > 0.8 * n.norm() ? q : Eigen::Vector2d::Zero());
  }
  return out;
}

}  // namespace

Result<PickFit> FitPick(const PointCloud& cloud, const KdTree& tree, const CloudScale& scale,
                        const Eigen::Vector3d& pick, const PickFitParams& params, const Progress& progress) {
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "cloud: empty");
  if (tree.size() != cloud.size()) return MakeError(ErrorCode::kInvalidData, "tree: not built on this cloud");
  if (!pick.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "pick: not a finite point");
  if (Status s = ValidateParams(params); !s.ok()) return s.error();
  if (!progress.Update("fit pick", 0.0)) return MakeError(ErrorCode::kCancelled, "fit pick cancelled");

  LocalSurfaceOptions surface_options;
  surface_options.base_radius = params.neighborhood_radius;
  auto surface = FitLocalSurface(tree, pick, scale, surface_options);
  if (!surface.ok()) return surface.error();
  const SurfaceClassification cls = ClassifySurface(*surface);
  PickFit out;
  out.kind = cls.kind;
  out.verdict = cls.verdict;
  if (surface->has_fit()) {
    out.neighborhood_radius = surface->fit().radius;
    if (std::abs(surface->fit().k1) > 0) out.curvature_radius = 1.0 / std::abs(surface->fit().k1);
  }
  const std::span<const Eigen::Vector3f> normals = cloud.has_normals() ? std::span<const Eigen::Vector3f>(cloud.normals())
                                                                        : std::span<const Eigen::Vector3f>();
  const double noise = std::max(scale.noise, 0.05 * scale.spacing);
  const double loss = params.robust_loss_scale > 0 ? params.robust_loss_scale : std::max(3.0 * noise, 0.3 * scale.spacing);
  Eigen::Vector3d origin = pick, axis = Eigen::Vector3d::UnitZ();
  double radius = 0.0;  // the first guess: the curvature radius, when the quadric gives one
  const bool undecided = cls.kind == SurfaceKind::kPlane || cls.verdict.reason.find("edge or clutter") != std::string::npos;
  if (cls.kind == SurfaceKind::kCylinder) {
    origin = surface->fit().foot;
    axis = surface->fit().dir2;
    radius = out.curvature_radius;
  } else if (undecided && !normals.empty()) {
    const double gauss_radius = std::max(8.0 * scale.spacing, 4.0 * noise);
    const GaussMapAxis g = NeighbourhoodAxis(tree, normals, pick, gauss_radius);
    if (g.planar) {
      out.kind = SurfaceKind::kPlane;
      out.verdict = FitVerdict::Refused("planar");
      return out;
    }
    // The section circle (and its checks below) decides from here on.
    out.kind = SurfaceKind::kCylinder;
    out.verdict = FitVerdict::Pipe();
    axis = g.axis;
    radius = gauss_radius;
  } else {
    return out;
  }
  out.band_width = params.band_width > 0 ? params.band_width : std::clamp(radius, 6.0 * scale.spacing, 0.3);
  AxisRefinementOptions axis_options;
  axis_options.band_width = out.band_width;
  axis_options.max_iterations = params.max_axis_iterations > 0 ? params.max_axis_iterations : 20;
  axis_options.convergence_deg = params.axis_convergence_deg > 0 ? params.axis_convergence_deg : 0.01;
  axis_options.normal_radius = std::clamp(0.5 * radius, 3.0 * scale.spacing, 8.0 * scale.spacing);
  CircleRefineOptions circle_options;
  circle_options.loss_scale = loss;
  CircleRansacOptions ransac;
  ransac.inlier_tolerance = loss;
  ransac.min_radius = std::max(0.003, 0.5 * scale.spacing);
  ransac.max_radius = kMaxPipeRadius;
  ransac.connect_gap = 3.0 * scale.spacing;
  ransac.normal_tolerance_deg = 20.0;
  for (int round = 0; round < params.rounds; ++round) {
    axis_options.radius_bound = 2.2 * radius + 5.0 * noise + 0.5 * out.band_width;
    auto refined = RefineAxis(tree, normals, origin, axis, axis_options, progress.Sub(0.1 + 0.3 * round, 0.25 + 0.3 * round));
    if (!refined.ok()) {
      if (refined.error().code == ErrorCode::kCancelled) return refined.error();
      out.verdict = FitVerdict::Refused("too few points (" + refined.error().message + ")");
      out.has_cylinder = false;
      return out;
    }
    axis = refined->axis;
    out.axis_iterations += refined->iterations;
    const SectionFrame frame = SectionFrame::Make(origin, axis);
    auto section = ProjectToSection(cloud.positions(), refined->band, frame);
    Circle2 start{frame.Project(out.cylinder.point), radius};
    if (round == 0) {
      // The circle of the clicked pipe, not of the clutter in the band.
      auto robust = FitCircleRansacThroughPick(section, SectionNormals(normals, refined->band, frame),
                                               frame.Project(pick), ransac);
      if (!robust.ok()) {
        out.verdict = FitVerdict::Refused("no section circle (" + robust.error().message + ")");
        out.has_cylinder = false;
        return out;
      }
      start = robust->circle;
      // Ceres sees that arc only: a Cauchy loss tames outliers, but a whole
      // neighbouring pipe in the band could still pull the circle over.
      std::vector<Eigen::Vector2d> arc;
      for (const uint32_t i : robust->inlier_indices) arc.push_back(section[i]);
      section = std::move(arc);
    }
    auto circle = RefineCircleCeres(section, start, circle_options);
    if (!circle.ok()) {
      out.verdict = FitVerdict::Refused("no section circle (" + circle.error().message + ")");
      out.has_cylinder = false;
      return out;
    }
    out.circle_iterations += circle->iterations;
    radius = circle->circle.radius;
    out.rms = circle->rms;
    out.cylinder = Cylinder{frame.Lift(circle->circle.centre), axis, radius};
    out.has_cylinder = true;
    out.band.clear();
    for (const uint32_t i : refined->band)
      if (std::abs(SignedSurfaceDistance(out.cylinder, cloud.positions()[i].cast<double>())) <= 3.0 * loss) out.band.push_back(i);
    // The next round's plane goes through the section centre, its band is
    // the annulus around the found circle.
    origin = out.cylinder.point;
    axis_options.annulus_radius = radius;
    axis_options.annulus_tolerance = 3.0 * loss;
    if (!progress.Update("fit pick", 0.25 + 0.3 * round))
      return MakeError(ErrorCode::kCancelled, "fit pick cancelled");
  }
  if (out.band.size() < kMinSectionPoints) {
    out.verdict = FitVerdict::Refused("too few points (" + std::to_string(out.band.size()) + " on the section)");
    out.has_cylinder = false;
    return out;
  }
  if (radius > kMaxPipeRadius) {
    out.kind = SurfaceKind::kPlane;
    out.verdict = FitVerdict::Refused("planar (section radius " + std::to_string(radius) + " m)");
    out.has_cylinder = false;
    return out;
  }
  if (out.rms > 1.5 * noise + 0.2 * scale.spacing) {
    out.verdict = FitVerdict::Refused("section is not a circle (rms " + std::to_string(out.rms * 1e3) + " mm)");
    out.has_cylinder = false;
    return out;
  }
  if (!SectionsAgreeAlongAxis(cloud, tree, out.cylinder, out.band_width, loss)) {
    out.verdict = FitVerdict::Refused("not cylindrical (bent axis)");
    out.has_cylinder = false;
    return out;
  }
  // The section and the curvature must tell the same story.
  if (out.verdict.confident && cls.kind == SurfaceKind::kCylinder && (radius > 2.5 * out.curvature_radius || radius < 0.4 * out.curvature_radius))
    out.verdict = FitVerdict::Flagged("section radius disagrees with the local curvature");
  if (!progress.Update("fit pick", 1.0)) return MakeError(ErrorCode::kCancelled, "fit pick cancelled");
  return out;
}

Result<PickFit> FitPick(const PointCloud& cloud, const KdTree& tree, const Eigen::Vector3d& pick,
                        const PickFitParams& params, const Progress& progress) {
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "cloud: empty");
  if (tree.size() != cloud.size()) return MakeError(ErrorCode::kInvalidData, "tree: not built on this cloud");
  auto scale = EstimateCloudScale(cloud, tree, {}, progress.Sub(0.0, 0.3));
  if (!scale.ok()) return scale.error();
  return FitPick(cloud, tree, *scale, pick, params, progress.Sub(0.3, 1.0));
}

}  // namespace asbuilt
