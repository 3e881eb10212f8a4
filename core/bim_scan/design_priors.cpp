#include "core/bim_scan/design_priors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asbuilt::bim_scan {

double HalfSize(const bim::DesignSection& s) {
  if (s.shape == bim::SectionShape::kRound) return s.radius;
  if (s.shape == bim::SectionShape::kRectangular) return 0.5 * std::max(s.width, s.height);
  return 0.0;
}

MepPriors PriorsFrom(const bim::DesignModel& design, const Eigen::Vector3d& origin) {
  MepPriors p;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  double duct_lo = std::numeric_limits<double>::infinity(), duct_hi = 0.0;
  for (const bim::DesignComponent& c : design.components) {
    for (const bim::DesignSection* s : {&c.section, &c.section2}) {
      if (s->shape == bim::SectionShape::kRound && s->radius > 0.0) {
        lo = std::min(lo, s->radius);
        hi = std::max(hi, s->radius);
      }
      if (s->shape == bim::SectionShape::kRectangular && s->width > 0.0 && s->height > 0.0) {
        duct_lo = std::min({duct_lo, s->width, s->height});
        duct_hi = std::max({duct_hi, s->width, s->height});
        p.duct_sections.emplace_back(s->width, s->height);
      }
    }
    if (c.fitting == bim::FittingKind::kNone) continue;
    FittingPrior f;
    f.kind = c.fitting;
    f.duct = c.kind == bim::DesignKind::kDuctFitting;
    f.centre = c.start - origin;
    f.main_half = HalfSize(c.section);
    f.bend_radius = c.bend_radius;
    for (const bim::DesignPort& port : c.ports) f.port_offsets.push_back(port.position - c.start);
    p.fittings.push_back(std::move(f));
  }
  // A size one step off the design's is still found (as-built substitutions);
  // hanger rods (a few mm) stay out.
  if (hi > 0.0) {
    p.min_pipe_radius = std::max(0.008, 0.7 * lo);
    p.max_pipe_radius = 1.4 * hi;
  }
  if (duct_hi > 0.0) {
    p.min_duct_side = std::max(0.05, 0.7 * duct_lo);
    p.max_duct_side = 1.4 * duct_hi;
  }
  return p;
}

const FittingPrior* NearestFitting(const MepPriors& priors, bim::FittingKind kind, bool duct,
                                   const Eigen::Vector3d& centre, double half, double max_distance) {
  const FittingPrior* best = nullptr;
  double best_d = max_distance;
  for (const FittingPrior& f : priors.fittings) {
    if (f.kind != kind || f.duct != duct || f.port_offsets.empty()) continue;
    if (half > 0.0 && std::abs(f.main_half - half) > 0.3 * std::max(f.main_half, half)) continue;
    const double d = (f.centre - centre).norm();
    if (d < best_d) {
      best_d = d;
      best = &f;
    }
  }
  return best;
}

}  // namespace asbuilt::bim_scan
