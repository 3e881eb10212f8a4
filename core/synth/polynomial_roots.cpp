#include "core/synth/polynomial_roots.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::synth {

double EvaluatePolynomial(std::span<const double> c, double x) {
  double value = 0.0;
  for (size_t i = c.size(); i-- > 0;) value = value * x + c[i];
  return value;
}

namespace {

std::vector<double> Derivative(std::span<const double> c) {
  std::vector<double> d;
  for (size_t i = 1; i < c.size(); ++i) d.push_back(static_cast<double>(i) * c[i]);
  return d;
}

// One root in [a, b] where f(a) and f(b) have opposite signs: Newton steps,
// falling back to bisection whenever a step leaves the bracket.
double RefineBracketed(std::span<const double> c, std::span<const double> dc, double a, double b,
                       double fa) {
  double x = 0.5 * (a + b);
  for (int iter = 0; iter < 100; ++iter) {
    const double fx = EvaluatePolynomial(c, x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double slope = EvaluatePolynomial(dc, x);
    double next = slope != 0.0 ? x - fx / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x)) || b - a <= 1e-15 * std::max(1.0, std::abs(x))) {
      return next;
    }
    x = next;
  }
  return x;
}

}  // namespace

std::vector<double> RealRootsInInterval(std::span<const double> coefficients, double lo,
                                        double hi) {
  std::vector<double> roots;
  if (!(lo <= hi)) return roots;
  size_t n = coefficients.size();
  while (n > 0 && coefficients[n - 1] == 0.0) --n;  // true degree
  const std::span<const double> c = coefficients.first(n);
  if (n <= 1) return roots;
  if (n == 2) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) roots.push_back(x);
    return roots;
  }
  const std::vector<double> dc = Derivative(c);
  std::vector<double> breaks = {lo};
  for (double x : RealRootsInInterval(dc, lo, hi)) breaks.push_back(x);
  breaks.push_back(hi);

  for (size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double a = breaks[i];
    const double b = breaks[i + 1];
    const double fa = EvaluatePolynomial(c, a);
    const double fb = EvaluatePolynomial(c, b);
    if (fa == 0.0) {
      if (roots.empty() || roots.back() != a) roots.push_back(a);
      continue;
    }
    if (fb == 0.0) continue;  // taken as the next piece's left end (or hi below)
    if ((fa < 0.0) != (fb < 0.0)) roots.push_back(RefineBracketed(c, dc, a, b, fa));
  }
  if (EvaluatePolynomial(c, hi) == 0.0 && (roots.empty() || roots.back() != hi)) {
    roots.push_back(hi);
  }
  return roots;
}

}  // namespace asbuilt::synth
