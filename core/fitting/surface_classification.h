// Recognition before fitting (step 2): is the pick's neighbourhood a plane,
// a cylinder or something else? Every threshold is a significance test
// against the curvature standard errors of the local quadric, which come
// from the measured noise and the point layout (spacing), so the same
// settings work for any scanner.
#pragma once

#include "core/fitting/fit_verdict.h"
#include "core/fitting/local_surface.h"

namespace asbuilt {

struct ClassificationOptions {
  double significance = 4.0;     // a curvature is non-zero when |k| > this x its std. error
  double min_curvature = 0.5;    // 1/m; flatter (radius > 2 m) counts as a plane
  // ... and so does a curvature whose sagitta over the patch (radius^2 |k1| / 2)
  // stays below this many noise sigmas: a bias of the fit, not a shape.
  double min_sagitta_noise = 1.0;
  double max_k2_ratio = 0.15;    // |k2| / |k1| above this (and significant) = doubly curved
  double flag_spread = 0.25;     // relative k1 change across scales that flags a pick...
  double refuse_spread = 0.5;    // ...and that refuses it (an edge: k1 ~ 1 / radius)
  // radius x |k1| above this: the patch bends further than a circle could
  // over it (an edge, or a pipe narrower than ~3 spacings).
  double max_bend = 1.3;
};

struct SurfaceClassification {
  SurfaceKind kind = SurfaceKind::kOther;
  FitVerdict verdict;     // confident only for a stable cylinder
  double spread = 0.0;    // largest significant relative k1 change between fair scales
  int stable_scales = 0;  // fair scales compared (1 = no stability evidence)
};

SurfaceClassification ClassifySurface(const LocalSurface& surface, const ClassificationOptions& options = {});

}  // namespace asbuilt
