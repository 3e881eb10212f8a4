#include "core/fitting/pick_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/fitting/axis_refinement.h"
#include "core/fitting/local_surface.h"
#include "core/fitting/section_circle.h"
#include "core/fitting/surface_classification.h"

namespace asbuilt {
namespace {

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

// A straight pipe has the same circle one radius up and down the axis; an
// elbow seen on its flank (where one curvature vanishes locally) does not:
// there the section centres leave the axis by ~ t^2 / (2 bend radius).
// Returns false only on evidence of a bent axis (too few points: no verdict).
bool SectionsAgreeAlongAxis(const PointCloud& cloud, const KdTree& tree, const Cylinder& c, double band_width,
                            double loss) {
  const double offset = std::max(c.radius, band_width);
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
  if (cls.kind != SurfaceKind::kCylinder) return out;

  const CurvatureFit& f = surface->fit();
  const double noise = std::max(scale.noise, 0.05 * scale.spacing);
  const double loss = params.robust_loss_scale > 0 ? params.robust_loss_scale : std::max(3.0 * noise, 0.3 * scale.spacing);
  double radius = out.curvature_radius;
  out.band_width = params.band_width > 0 ? params.band_width : std::clamp(radius, 6.0 * scale.spacing, 0.3);
  AxisRefinementOptions axis_options;
  axis_options.band_width = out.band_width;
  axis_options.max_iterations = params.max_axis_iterations > 0 ? params.max_axis_iterations : 20;
  axis_options.convergence_deg = params.axis_convergence_deg > 0 ? params.axis_convergence_deg : 0.01;
  axis_options.normal_radius = std::clamp(0.5 * radius, 3.0 * scale.spacing, 8.0 * scale.spacing);
  const std::span<const Eigen::Vector3f> normals = cloud.has_normals() ? std::span<const Eigen::Vector3f>(cloud.normals())
                                                                        : std::span<const Eigen::Vector3f>();
  Eigen::Vector3d origin = f.foot, axis = f.dir2;
  CircleRefineOptions circle_options;
  circle_options.loss_scale = loss;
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
    const auto section = ProjectToSection(cloud.positions(), refined->band, frame);
    auto start = round == 0 ? FitCircleAlgebraic(section) : Result<Circle2>(Circle2{frame.Project(out.cylinder.point), radius});
    if (!start.ok()) {
      out.verdict = FitVerdict::Refused("no section circle (" + start.error().message + ")");
      out.has_cylinder = false;
      return out;
    }
    auto circle = RefineCircleCeres(section, *start, circle_options);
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
  if (out.verdict.confident && (radius > 2.5 * out.curvature_radius || radius < 0.4 * out.curvature_radius))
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
