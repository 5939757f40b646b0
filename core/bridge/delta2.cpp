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
  // Closed form, used as Newton's start: with s = sin(delta2), G = C reads
  //   b s sqrt(1 - s^2) = C - a s^2,  a = cos(theta) + u*/2,  b = sin(theta),
  // and squaring gives a quadratic in y = s^2: (a^2 + b^2) y^2 - (b^2 + 2aC) y + C^2 = 0. The
  // physical root (smallest delta2) is the smaller y, written in product form to avoid
  // cancellation: y = 2C^2 / (b^2 + 2aC + b sqrt(b^2 + 4aC - 4C^2)). Checked against pure Newton on
  // 5040 (r, theta, u*, delta1) to <= 2.3e-13 (the worst near delta2 = 90deg, theta = 0, where
  // both are ill-conditioned); one Newton step then polishes to rounding.
  const double ct = std::cos(theta), st = std::sin(theta);
  const double a = ct + 0.5 * ustar, b = st;
  const double disc = std::max(0.0, b * b + 4 * a * c - 4 * c * c);
  const double y = 2 * c * c / (b * b + 2 * a * c + b * std::sqrt(disc));
  const double s0 = std::min(1.0, std::sqrt(y));
  double x = std::clamp(std::asin(s0), lo, hi);
  for (int it = 0; it < 100; ++it) {
    // One sin/cos pair per iteration: sin(x + theta) and sin(2x + theta) by angle addition (both
    // terms of sin(x + theta) are >= 0 here, so no cancellation in the residual).
    const double sx = std::sin(x), cx = std::cos(x);
    const double fx = sx * (sx * ct + cx * st) + 0.5 * ustar * sx * sx - c;
    if (fx == 0) return x;
    if (fx < 0) lo = x; else hi = x;
    const double s2 = 2 * sx * cx, c2 = (cx - sx) * (cx + sx);
    const double d = s2 * ct + c2 * st + 0.5 * ustar * s2;
    // Converged once the Newton step is at the residual's rounding noise (a few ulp); tested before
    // the bracket check, because a sub-ulp step leaves x on the bracket end it just set.
    if (d > 0 && std::abs(fx / d) <= 8 * std::numeric_limits<double>::epsilon() * x) return x - fx / d;
    double xn = (d > 0) ? x - fx / d : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (hi - lo <= 2 * std::numeric_limits<double>::epsilon() * hi) return 0.5 * (lo + hi);
    x = xn;
  }
  return x;
}

}  // namespace pendular::bridge
