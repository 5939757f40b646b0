#include "bridge/delta2.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pendular::bridge {
namespace {
constexpr double kHalfPi = std::numbers::pi / 2;

double g_prime(double x, double theta, double ustar) {
  return std::sin(2 * x + theta) + 0.5 * ustar * std::sin(2 * x);
}

// Bisection for a sign change of f on [a, b] (f(a) and f(b) of opposite sign or zero).
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 0; ++i) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) break;
    const double fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}
}  // namespace

double force_constant(double r, double theta_rad, double ustar, double delta1_rad) noexcept {
  const double s = std::sin(delta1_rad) / r;
  return s * std::sin(delta1_rad + theta_rad) + 0.5 * ustar * s * s;
}

double delta2_residual(double x, double theta_rad, double ustar, double c) noexcept {
  const double s = std::sin(x);
  return s * std::sin(x + theta_rad) + 0.5 * ustar * s * s - c;
}

Delta2Roots delta2_roots(double theta, double ustar, double c) noexcept {
  Delta2Roots out;
  auto f = [&](double x) { return delta2_residual(x, theta, ustar, c); };
  const double top = kHalfPi - theta;  // end of the monotone (physical) branch
  // Branch 1: (0, top], G increasing.
  if (f(top) >= 0) {
    out.roots_rad[out.count] = bisect(f, 0.0, top);
    out.physical = out.count;
    ++out.count;
  }
  if (theta <= 0) return out;  // G increasing on all of (0, pi/2]
  // Branch 2/3: the maximum xm of G in [top, pi/2] (G' >= 0 at top, G' = -sin(theta) < 0 at pi/2).
  const double xm = bisect([&](double x) { return -g_prime(x, theta, ustar); }, top, kHalfPi);
  const double fm = f(xm), ft = f(top), fe = f(kHalfPi);
  // Rising part (top, xm]: a root only if G(top) < C <= G(xm).
  if (ft < 0 && fm >= 0 && out.count < 2) out.roots_rad[out.count++] = bisect(f, top, xm);
  // Falling part (xm, pi/2]: a root if G(pi/2) <= C < G(xm).
  if (fm > 0 && fe <= 0 && out.count < 2) out.roots_rad[out.count++] = bisect(f, xm, kHalfPi);
  return out;
}

double delta2_physical(double theta, double ustar, double c) noexcept {
  const double top = kHalfPi - theta;
  double lo = 0.0, hi = top;
  const double fhi = delta2_residual(hi, theta, ustar, c);
  if (!(c > 0)) return -1.0;
  // C = G(top) up to rounding happens exactly for r = 1, delta1 = top (both ends at the neck); at
  // theta = 0 G'(top) = 0 there, so Newton would crawl: return the end point.
  if (std::abs(fhi) <= 8 * std::numeric_limits<double>::epsilon() * c) return top;
  if (fhi < 0) return -1.0;  // C above the monotone branch: no physical root
  // Initial guess: small-angle solution of G ~ x sin(theta) + x^2 (1 + u*/2) ... = C.
  const double a = std::cos(theta) + 0.5 * ustar, b = std::sin(theta);
  double x = 2 * c / (b + std::sqrt(b * b + 4 * a * c));
  x = std::clamp(x, lo, hi);
  for (int it = 0; it < 100; ++it) {
    const double fx = delta2_residual(x, theta, ustar, c);
    if (fx == 0) return x;
    if (fx < 0) lo = x; else hi = x;
    const double d = g_prime(x, theta, ustar);
    double xn = (d > 0) ? x - fx / d : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (std::abs(xn - x) <= 2 * std::numeric_limits<double>::epsilon() * x) return xn;
    if (hi - lo <= 2 * std::numeric_limits<double>::epsilon() * hi) return 0.5 * (lo + hi);
    x = xn;
  }
  return x;
}

}  // namespace pendular::bridge
