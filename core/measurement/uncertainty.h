// First-order propagation of the plane fits' uncertainty (plane_fit.h) into
// any quantity computed from the planes: each plane's three independent
// parameters (offset at the centroid, tilt towards either in-plane axis) are
// moved by one standard deviation each way, the quantity's central
// difference is its sensitivity, and the variances add (planes fitted to
// disjoint points are independent).
#pragma once

#include <functional>
#include <span>

#include "core/segmentation/plane_fit.h"

namespace asbuilt {

using PlaneFunction = std::function<double(std::span<const PlaneFit> planes)>;

// parameter 0 = offset, 1 = tilt towards axis1, 2 = towards axis2; sigmas
// in units of that parameter's standard deviation.
PlaneFit PerturbPlane(const PlaneFit& plane, int parameter, double sigmas);

// One standard deviation of f(planes).
double PropagateSigma(std::span<const PlaneFit> planes, const PlaneFunction& f);

}  // namespace asbuilt
