// Real roots of a polynomial within an interval, robustly: the roots of the
// derivative split the interval into monotonic pieces, and each piece with a
// sign change holds exactly one root, found by safeguarded Newton steps.
// Used for the exact ray-torus intersection (a quartic).
#pragma once

#include <span>
#include <vector>

namespace asbuilt::synth {

// coefficients[i] multiplies x^i. Returns the roots in [lo, hi], ascending.
// A root of even multiplicity is found only where the polynomial is exactly
// zero at a critical point (a ray grazing a torus may be missed; it has
// measure zero).
std::vector<double> RealRootsInInterval(std::span<const double> coefficients, double lo, double hi);

double EvaluatePolynomial(std::span<const double> coefficients, double x);

}  // namespace asbuilt::synth
