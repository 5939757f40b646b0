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

// Gauss-Kronrod 10/21 nodes on [-1, 1] (from Boost.Math), with the Gauss weights mapped onto the
// Kronrod node indices so one set of 21 evaluations gives both estimates.
struct GK21 {
  std::array<double, 11> x{}, wk{}, wg{};  // x[0] = 0; wg = 0 on Kronrod-only nodes
  GK21() {
    using K = boost::math::quadrature::gauss_kronrod<double, 21>;
    using G = boost::math::quadrature::gauss<double, 10>;
    const auto& kx = K::abscissa();
    const auto& kw = K::weights();
    const auto& gx = G::abscissa();
    const auto& gw = G::weights();
    for (std::size_t i = 0; i < 11; ++i) {
      x[i] = kx[i];
      wk[i] = kw[i];
      wg[i] = 0;
      for (std::size_t j = 0; j < gx.size(); ++j)
        if (std::abs(gx[j] - kx[i]) < 1e-14) wg[i] = gw[j];
    }
  }
};
const GK21& gk() {
  static const GK21 rule;
  return rule;
}

// The integrand in the Mercator-type variable u, beta = alpha + pi/2 = 2 atan(e^u):
// cos(alpha) = sin(beta) = sech(u), sin(alpha) = -tanh(u), dbeta = sech(u) du.
// Why: at u* = 0, dz/dalpha = C / cos(alpha) has poles at alpha = -+90deg, i.e. right next to the ends
// when delta + theta -> 0 (vertical end tangents); in u it becomes the constant C (the catenoid), and
// for u* > 0 every integrand is smooth and decays at the ends. cos(alpha) = sech(u) also keeps full
// relative accuracy at almost vertical tangents, where cos(alpha) computed from alpha would not.
struct Integrand {
  double c, ustar;
  bool mercator;  // true: variable u as above; false: variable alpha itself (u* C not small)
  template <std::size_t N>
  void operator()(double u, std::array<double, N>& f) const {
    double w, th;
    if (mercator) {
      w = 1.0 / std::cosh(u);  // cos(alpha) = sech(u) = dbeta/du
      th = std::tanh(u);       // -sin(alpha), full relative accuracy near the neck
    } else {
      w = std::cos(u);
      th = std::sin(u);
    }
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
};

// u of the end points: u0 = ln tan(beta0/2) with beta0 = delta1 + theta; uf = -ln tan(betaf'/2)
// with betaf' = delta2 + theta (the large sphere's end is beta = pi - betaf').
double u_of_beta(double beta) { return std::log(std::tan(0.5 * beta)); }

// Choice of variable. In alpha, zeta(alpha) has its nearest complex singularity (pole for u* = 0,
// branch points cos(alpha) = +-i sqrt(2 u* C) otherwise) at a distance ~ max(beta_end, sqrt(2 u* C))
// from an end, so Gauss-Kronrod in alpha converges in one panel unless that is small; then the
// Mercator variable u, which maps that end to infinity with a decaying integrand, is used instead.
// (In u a large-u*C bridge has a sech^2-peaked integrand and needs more panels: alpha is better.)
// Measured over r in [1, 20], theta in [0, 89], u* in [0, 2e4], delta1 in (0, 90 - theta]: with
// the switch at sqrt(2 u* C) = 1 the p95 of evaluations is 147 and the max 399; alpha everywhere
// gives a max of 1239, u everywhere is 3-9x slower for steep high-u* bridges.
bool use_mercator(double ustar, double c) { return 2 * ustar * c < 1.0; }

template <std::size_t N>
struct Segment {
  double a, b;
  std::array<double, N> val, err;
};

template <std::size_t N>
void gk_segment(const Integrand& f, Segment<N>& s) {
  const GK21& q = gk();
  const double m = 0.5 * (s.a + s.b), h = 0.5 * (s.b - s.a);
  std::array<double, N> k{}, g{}, y{};
  f(m, y);
  for (std::size_t j = 0; j < N; ++j) {
    k[j] = q.wk[0] * y[j];
    g[j] = q.wg[0] * y[j];
  }
  for (std::size_t i = 1; i < 11; ++i) {
    std::array<double, N> y1{}, y2{};
    f(m - h * q.x[i], y1);
    f(m + h * q.x[i], y2);
    for (std::size_t j = 0; j < N; ++j) {
      const double sum = y1[j] + y2[j];
      k[j] += q.wk[i] * sum;
      g[j] += q.wg[i] * sum;
    }
  }
  for (std::size_t j = 0; j < N; ++j) {
    s.val[j] = h * k[j];
    s.err[j] = std::abs(h * (k[j] - g[j]));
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
  evals += 21;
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
    evals += 42;
    ++n;
  }
}

}  // namespace

BridgeState solve_fast(double r, double theta, double ustar, double d1, double rel_tol) {
  BridgeState b;
  const double c = force_constant(r, theta, ustar, d1);
  const double d2 = delta2_physical(theta, ustar, c);
  if (!(d2 > 0)) {
    b.status = Status::no_delta2_root;
    b.message = "Eq. (6) has no root delta2 in (0, 90 - theta]";
    return b;
  }
  const bool merc = use_mercator(ustar, c);
  const double u0 = merc ? u_of_beta(d1 + theta) : d1 + theta - kPi / 2;
  const double uf = merc ? -u_of_beta(d2 + theta) : kPi / 2 - d2 - theta;
  std::array<double, 5> I{};
  long long evals = 0;
  bool ok = true;
  // A zero-length meniscus (r = 1, delta1 = 90deg - theta: both ends at the neck) has no integrals;
  // rounding can leave u0, uf a few ulp apart, which is not a quadrature problem.
  const double span_alpha = kPi - (d1 + theta) - (d2 + theta);
  if (span_alpha > 8 * std::numeric_limits<double>::epsilon() && uf > u0) ok = integrate<5>(Integrand{c, ustar, merc}, u0, uf, rel_tol, I, evals);
  detail::fill_state<double>(b, r, theta, ustar, d1, d2, c, I[0], kPi * I[1], 2 * kPi * I[2],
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
  const double u0 = merc ? u_of_beta(d1 + theta) : a0;
  // beta = alpha + pi/2; for alpha > 0 use the reflected form to keep tan(beta/2) accurate.
  const double u = !merc ? alpha : (alpha <= 0) ? u_of_beta(alpha + kPi / 2) : -u_of_beta(kPi / 2 - alpha);
  std::array<double, 1> I{};
  long long evals = 0;
  if (u > u0) integrate<1>(Integrand{c, ustar, merc}, u0, u, rel_tol, I, evals);
  return I[0];
}

}  // namespace pendular::bridge
