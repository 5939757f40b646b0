#include "bridge/fast.h"

#include <algorithm>
#include <array>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "bridge/delta2.h"
#include "bridge/detail.h"

namespace pendular::bridge {
namespace {

constexpr double kPi = std::numbers::pi;

// Gauss-Kronrod (P-1)/2 / P nodes on [-1, 1] (from Boost.Math), with the Gauss weights mapped onto
// the Kronrod node indices so one set of P evaluations gives both estimates.
template <unsigned P>
struct GKRule {
  static constexpr std::size_t H = (P + 1) / 2;  // non-negative nodes
  std::array<double, H> x{}, wk{}, wg{};         // x[0] = 0; wg = 0 on Kronrod-only nodes
  GKRule() {
    using K = boost::math::quadrature::gauss_kronrod<double, P>;
    using G = boost::math::quadrature::gauss<double, (P - 1) / 2>;
    const auto& kx = K::abscissa();
    const auto& kw = K::weights();
    const auto& gx = G::abscissa();
    const auto& gw = G::weights();
    for (std::size_t i = 0; i < H; ++i) {
      x[i] = kx[i];
      wk[i] = kw[i];
      wg[i] = 0;
      for (std::size_t j = 0; j < gx.size(); ++j)
        if (std::abs(gx[j] - kx[i]) < 1e-14) wg[i] = gw[j];
    }
  }
};
template <unsigned P>
const GKRule<P>& gk() {
  static const GKRule<P> rule;
  return rule;
}
// 7/15-point panels: measured over a 1575-bridge grid at rel_tol 1e-10, the median bridge needs one
// panel (15 evaluations; median 15 / p95 135 / max 375, errors <= 5e-13); 10/21 panels cost 21 at
// the median for the same accuracy, and the median is what the time budget is about.
constexpr unsigned kPoints = 15;

// The integrand in the Mercator-type variable u, beta = alpha + pi/2 = 2 atan(e^u):
// cos(alpha) = sin(beta) = sech(u), sin(alpha) = tanh(u), tan(alpha) = sinh(u), dalpha = sech(u) du.
// Why: at u* = 0, dz/dalpha = C / cos(alpha) has poles at alpha = -+90deg, i.e. right next to the ends
// when delta + theta -> 0 (vertical end tangents); in u it becomes the constant C (the catenoid), and
// for u* > 0 every integrand is smooth and decays at the ends. cos(alpha) = sech(u) also keeps full
// relative accuracy at almost vertical tangents, where cos(alpha) computed from alpha would not.
struct Integrand {
  double c, ustar;
  bool mercator;  // true: variable u as above; false: variable alpha itself (u* C not small)
  // Integrands at a point given cos(alpha) = w and sin(alpha) = th.
  template <std::size_t N>
  void at(double w, double th, std::array<double, N>& f) const {
    const double zeta = 2 * c / (w + std::sqrt(w * w + 2 * ustar * c));
    const double inv_d = (mercator ? w : 1.0) / (w + ustar * zeta);  // with Jacobian dbeta/du = w
    const double dz = zeta * w * inv_d;           // dz/du
    f[0] = dz;
    if constexpr (N > 1) {
      const double z2d = zeta * zeta * inv_d;  // zeta ds/du
      f[1] = zeta * zeta * dz;                 // -> V: pi int zeta^2 dz
      f[2] = z2d;                              // -> S: 2 pi int zeta ds
      f[3] = z2d * w * w;                      // -> pi_rr: pi int zeta cos(alpha) dz
      f[4] = z2d * th * th;                    // -> pi_zz: 2 pi int zeta sin^2(alpha)/cos(alpha) dz
    }
  }
  template <std::size_t N>
  void operator()(double u, std::array<double, N>& f) const {
    if (mercator) {
      // One expm1 and one sqrt: t = e^{2|u|} - 1, tanh|u| = t/(t+2) (full relative accuracy near
      // the neck, u -> 0), sech u = 2 sqrt(1+t)/(t+2); |u| so that 1 + t never cancels.
      const double t = std::expm1(2 * std::abs(u));
      const double inv = 1.0 / (t + 2);
      at<N>(2 * std::sqrt(1 + t) * inv, std::copysign(t * inv, u), f);
    } else {
      at<N>(std::cos(u), std::sin(u), f);
    }
  }
  // The pair of nodes m -+ d. In alpha, by angle addition from cos/sin of m and d: one sin/cos pair
  // per node pair instead of two. (Where cos(alpha) is tiny this loses its relative accuracy, but
  // alpha is only used for sqrt(2 u* C) >= 1, where zeta no longer depends on cos(alpha) there and
  // the integrands are O(cos alpha): the error stays absolute ~1e-16 of the integrand scale.)
  // In u: e^{u} = e^{m} e^{-+d} (one exp per pair), sech u = 2 e^u / (e^{2u} + 1) (no cancellation
  // for any u), tanh u = (e^{2u} - 1)/(e^{2u} + 1), which cancels for small |u|: there (|u| < 1/2)
  // the expm1 form is used instead.
  void mercator_at_exp(double u, double eu, std::array<double, 5>& f) const {
    if (std::abs(u) < 0.5) {
      (*this)(u, f);
      return;
    }
    const double e2 = eu * eu, inv = 1.0 / (e2 + 1);
    at<5>(2 * eu * inv, (e2 - 1) * inv, f);
  }
  template <std::size_t N>
  void pair(double m, double cm, double sm, double d, std::array<double, N>& lo,
            std::array<double, N>& hi) const {
    if (mercator) {
      if constexpr (N == 5) {
        // cm carries e^{m} for the Mercator variable (see gk_segment).
        const double ed = std::exp(d);
        mercator_at_exp(m - d, cm / ed, lo);
        mercator_at_exp(m + d, cm * ed, hi);
      } else {
        (void)sm;
        (*this)(m - d, lo);
        (*this)(m + d, hi);
      }
    } else {
      const double cd = std::cos(d), sd = std::sin(d);
      at<N>(cm * cd + sm * sd, sm * cd - cm * sd, lo);
      at<N>(cm * cd - sm * sd, sm * cd + cm * sd, hi);
    }
  }
};

// Choice of variable. In alpha, zeta(alpha) has its nearest complex singularity (pole for u* = 0,
// branch points cos(alpha) = +-i sqrt(2 u* C) otherwise) at a distance ~ max(beta_end, sqrt(2 u* C))
// from an end, so Gauss-Kronrod in alpha converges in one panel unless that is small; then the
// Mercator variable u, which maps that end to infinity with a decaying integrand, is used instead.
// (In u a large-u*C bridge has a sech^2-peaked integrand and needs more panels: alpha is better.)
// Measured on 441 physical bridges (r 1..10, theta 0..80, u* 0..1e4): u wins or ties for every
// bridge with sqrt(2 u* C) < 0.1, alpha for every one with sqrt(2 u* C) >= 3; a switch at 1 gives
// mean 44 / p95 165 evaluations (at 0.5: 43 / 165, at 3: 48 / 195); alpha everywhere has a max
// of 1239 on the test grid.
bool use_mercator(double ustar, double c) { return 2 * ustar * c < 1.0; }

template <std::size_t N>
struct Segment {
  double a, b;
  std::array<double, N> val, err;
};

template <std::size_t N>
void gk_segment(const Integrand& f, Segment<N>& s) {
  const auto& q = gk<kPoints>();
  const double m = 0.5 * (s.a + s.b), h = 0.5 * (s.b - s.a);
  std::array<double, N> k{}, g{}, y{};
  // Per-panel values for Integrand::pair: cos/sin of the centre in alpha, e^{centre} in u.
  const double cm = f.mercator ? std::exp(m) : std::cos(m), sm = f.mercator ? 0.0 : std::sin(m);
  if (f.mercator) f(m, y); else f.at(cm, sm, y);
  for (std::size_t j = 0; j < N; ++j) {
    k[j] = q.wk[0] * y[j];
    g[j] = q.wg[0] * y[j];
  }
  for (std::size_t i = 1; i < q.H; ++i) {
    std::array<double, N> y1{}, y2{};
    f.pair(m, cm, sm, h * q.x[i], y1, y2);
    for (std::size_t j = 0; j < N; ++j) {
      const double sum = y1[j] + y2[j];
      k[j] += q.wk[i] * sum;
      g[j] += q.wg[i] * sum;
    }
  }
  for (std::size_t j = 0; j < N; ++j) {
    s.val[j] = h * k[j];
    // QUADPACK's estimate: |K - G| is the error of the Gauss rule; the Kronrod result is far more
    // accurate, which (200 |K - G| / |K|)^1.5 |K| models (validated against the arc-length solver).
    const double e = std::abs(h * (k[j] - g[j])), a = std::abs(s.val[j]);
    const double ratio = 200 * e / a;
    s.err[j] = (a > 0 && e > 0) ? a * std::min(1.0, ratio * std::sqrt(ratio)) : e;
  }
}

// Global adaptive Gauss-Kronrod on [a, b] for N non-negative integrands: bisect the segment with the
// largest error relative to its component's tolerance until every total error estimate is below
// rel_tol * |total|. Fixed-size storage: no allocation. Returns false if the budget ran out.
template <std::size_t N>
bool integrate(const Integrand& f, double a, double b, double rel_tol, std::array<double, N>& out,
               long long& evals) {
  constexpr int kMaxSeg = 96;
  std::array<Segment<N>, kMaxSeg> seg;
  int n = 1;
  seg[0].a = a;
  seg[0].b = b;
  gk_segment<N>(f, seg[0]);
  evals += kPoints;
  for (;;) {
    std::array<double, N> tot{}, etot{};
    for (int i = 0; i < n; ++i)
      for (std::size_t j = 0; j < N; ++j) {
        tot[j] += seg[i].val[j];
        etot[j] += seg[i].err[j];
      }
    bool done = true;
    for (std::size_t j = 0; j < N; ++j)
      if (etot[j] > rel_tol * std::abs(tot[j]) + std::numeric_limits<double>::min()) done = false;
    out = tot;
    if (done) return true;
    if (n + 1 > kMaxSeg) return false;
    // Segment with the worst error relative to the tolerance of its component.
    int worst = 0;
    double wmax = -1;
    for (int i = 0; i < n; ++i)
      for (std::size_t j = 0; j < N; ++j) {
        const double e = seg[i].err[j] / (rel_tol * std::abs(tot[j]) + 1e-300);
        if (e > wmax) {
          wmax = e;
          worst = i;
        }
      }
    const double m = 0.5 * (seg[worst].a + seg[worst].b);
    if (!(m > seg[worst].a && m < seg[worst].b)) return false;  // cannot split further
    seg[n].a = m;
    seg[n].b = seg[worst].b;
    seg[worst].b = m;
    gk_segment<N>(f, seg[worst]);
    gk_segment<N>(f, seg[n]);
    evals += 2 * kPoints;
    ++n;
  }
}

}  // namespace

BridgeState solve_fast(double r, double theta, double ustar, double d1, double rel_tol) {
  BridgeState b;
  // Every trigonometric value is computed once (they are ~1/3 of a one-panel solve).
  const detail::AngleTrig<double> t1(d1);
  const double b0 = d1 + theta, sb0 = std::sin(b0), cb0 = std::cos(b0);
  const double s1 = t1.sin_d / r;
  const double c = s1 * sb0 + 0.5 * ustar * s1 * s1;  // Eq. (6) at the small sphere = F*
  // r = 1: G(delta1) = C holds identically (same expression on both spheres), so delta2 = delta1
  // exactly, as in the published implementation; Newton would only add rounding (and crawl near
  // delta1 = 90deg at theta = 0, where G' -> 0).
  const double d2 = (r == 1.0) ? d1 : delta2_physical(theta, ustar, c);
  if (!(d2 > 0)) {
    b.status = Status::no_delta2_root;
    b.message = "Eq. (6) has no root delta2 in (0, 90 - theta]";
    return b;
  }
  const detail::AngleTrig<double> t2(d2);
  const bool merc = use_mercator(ustar, c);
  double u0, uf;
  if (merc) {
    // sinh(u) = tan(alpha): u0 = asinh(tan(alpha0)) = -asinh(cot(delta1 + theta)), and
    // uf = asinh(cot(delta2 + theta)); cot from sin/cos keeps full accuracy for small angles.
    const double bf = d2 + theta;
    u0 = -std::asinh(cb0 / sb0);
    uf = std::asinh(std::cos(bf) / std::sin(bf));
  } else {
    u0 = b0 - kPi / 2;
    uf = kPi / 2 - d2 - theta;
  }
  std::array<double, 5> I{};
  long long evals = 0;
  bool ok = true;
  // A zero-length meniscus (r = 1, delta1 = 90deg - theta: both ends at the neck) has no integrals;
  // rounding can leave u0, uf a few ulp apart, which is not a quadrature problem.
  const double span_alpha = kPi - (d1 + theta) - (d2 + theta);
  if (span_alpha > 8 * std::numeric_limits<double>::epsilon() && uf > u0)
    ok = integrate<5>(Integrand{c, ustar, merc}, u0, uf, rel_tol, I, evals);
  detail::fill_state<double>(b, r, theta, ustar, d1, d2, t1, t2, c, I[0], kPi * I[1], 2 * kPi * I[2],
                             kPi * I[3], 2 * kPi * I[4], detail::neck_radius(ustar, c));
  b.work = evals;
  if (!ok) {
    b.status = Status::not_converged;
    b.message = "quadrature did not reach rel_tol within its segment budget";
  }
  return b;
}

double fast_axial_position(double r, double theta, double ustar, double d1, double d2,
                           double alpha, double rel_tol) {
  const double c = force_constant(r, theta, ustar, d1);
  const double a0 = d1 + theta - kPi / 2, af = kPi / 2 - d2 - theta;
  if (!(alpha >= a0 - 1e-15 && alpha <= af + 1e-15)) return std::numeric_limits<double>::quiet_NaN();
  if (alpha <= a0) return 0.0;
  const bool merc = use_mercator(ustar, c);
  // sinh(u) = tan(alpha) (see Integrand).
  const double u0 = merc ? -std::asinh(std::cos(d1 + theta) / std::sin(d1 + theta)) : a0;
  const double u = merc ? std::asinh(std::tan(alpha)) : alpha;
  std::array<double, 1> I{};
  long long evals = 0;
  if (u > u0) integrate<1>(Integrand{c, ustar, merc}, u0, u, rel_tol, I, evals);
  return I[0];
}

}  // namespace pendular::bridge
