#include "core/fitting/surface_classification.h"

#include <algorithm>
#include <cmath>

namespace asbuilt {
namespace {

// Largest relative change of k1 between the chosen scale and the (up to two)
// fair scales below it, counting only changes beyond their combined error.
double CurvatureSpread(const LocalSurface& s, double significance, int& compared) {
  const CurvatureFit& c = s.fit();
  double spread = 0.0;
  compared = 1;
  for (int i = s.chosen - 1; i >= std::max(0, s.chosen - 2); --i) {
    const CurvatureFit& f = s.fits[static_cast<size_t>(i)];
    ++compared;
    const double diff = std::abs(std::abs(f.k1) - std::abs(c.k1));
    const double sigma = std::hypot(f.sigma_k1, c.sigma_k1);
    if (diff > significance * sigma) spread = std::max(spread, diff / std::abs(c.k1));
  }
  return spread;
}

}  // namespace

SurfaceClassification ClassifySurface(const LocalSurface& surface, const ClassificationOptions& options) {
  SurfaceClassification out;
  if (surface.fits.empty() || !surface.fits.front().valid) {
    out.verdict = FitVerdict::Refused("too few points");
    return out;
  }
  if (!surface.has_fit()) {
    out.verdict = FitVerdict::Refused("not a smooth surface (edge or clutter)");
    return out;
  }
  const CurvatureFit& f = surface.fit();
  const double k1 = std::abs(f.k1), k2 = std::abs(f.k2);
  const double sagitta = 0.5 * f.radius * f.radius * k1;
  if (k1 <= options.significance * f.sigma_k1 || k1 < options.min_curvature ||
      sagitta < options.min_sagitta_noise * surface.noise) {
    out.kind = SurfaceKind::kPlane;
    out.verdict = FitVerdict::Refused("planar");
    return out;
  }
  if (f.radius * k1 > options.max_bend) {
    out.verdict = FitVerdict::Refused("not a smooth surface (edge or clutter)");
    return out;
  }
  if (k2 > options.significance * f.sigma_k2 && k2 > options.max_k2_ratio * k1) {
    out.verdict = FitVerdict::Refused("not cylindrical (doubly curved)");
    return out;
  }
  out.spread = CurvatureSpread(surface, options.significance, out.stable_scales);
  if (out.spread > options.refuse_spread) {
    out.verdict = FitVerdict::Refused("unstable curvature (edge or clutter)");
    return out;
  }
  out.kind = SurfaceKind::kCylinder;
  out.verdict = out.spread > options.flag_spread ? FitVerdict::Flagged("unstable curvature") : FitVerdict::Pipe();
  return out;
}

}  // namespace asbuilt
