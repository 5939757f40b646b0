#include "tables/column.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "bridge/branch.h"
#include "bridge/solve.h"

namespace pendular::tables::detail {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Steps of the scans past delta1 = 90 deg - theta (continued branch), as a fraction of the
// continuation range: the branch there is smooth and d* falls monotonically to contact.
constexpr int kContinuationSteps = 64;

struct Branch {
  double r, theta, ustar;
  long long* solves;
  double top() const { return std::numbers::pi / 2 - theta; }
  // Largest delta1 the continued profile can have: it needs alpha0 = delta1 + theta - 90 deg
  // below alphaf = 90 deg - delta2 - theta, i.e. delta1 + delta2 < 180 deg - 2 theta.
  double limit() const { return std::numbers::pi - 2 * theta; }
  bridge::BridgeState at(double d1) const {
    ++*solves;
    return bridge::solve_rad(r, theta, ustar, d1);
  }
  // A usable solve: converged and, past the admissible end, a profile of positive length (at the
  // end itself r = 1 has a zero-length meniscus, both contact lines at the neck).
  bool usable(const bridge::BridgeState& b) const { return b.ok() && (b.delta1_rad <= top() || b.zf > 0); }
  double d(double d1) const {
    const bridge::BridgeState b = at(d1);
    return usable(b) ? b.dstar : -std::numeric_limits<double>::max();
  }
};

NodeValues values_of(const bridge::BridgeState& b) {
  NodeValues v{};
  v[kF] = b.fstar;
  v[kV] = b.vstar;
  v[kDelta1] = b.delta1_rad;
  v[kDelta2] = b.delta2_rad;
  v[kPiRR] = b.pi_rr;
  v[kPiZZ] = b.pi_zz;
  return v;
}

// Root of f on [a, b] with f(a) <= 0 <= f(b) (or the reverse), TOMS 748, bounded iterations.
template <class F>
double root(F f, double a, double b, double fa, double fb) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  std::uintmax_t iters = 100;
  const auto res = boost::math::tools::toms748_solve(
      f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(46), iters);
  return 0.5 * (res.first + res.second);
}

struct Rupture {
  bool ok = false;
  std::string error;
  double dstar = 0, delta1 = 0;
  bridge::BridgeState bridge;
};

// The maximum of d*(delta1) on the continued branch. bridge::rupture() finds it on the admissible
// range (0, 90 deg - theta]; if d* still rises at that end, the maximum lies past it (then the
// (r, u*) has no admissible stable bridge at all) and is found by a scan and Brent's method on the
// continued curve, so that d*_rupt stays one smooth function of (r, u*) for the interpolation.
Rupture rupture_continued(const Branch& br) {
  Rupture out;
  const bridge::RuptureResult rup = bridge::rupture(br.r, br.theta * kRadToDeg, br.ustar);
  *br.solves += 150;  // rupture()'s documented cost; it does not report its count
  if (rup.status != bridge::Status::ok || !(rup.dstar_rupture > 0)) {
    out.error = "no rupture found at r = " + std::to_string(br.r) + ", u* = " + std::to_string(br.ustar) +
                ": " + rup.message;
    return out;
  }
  const double top = br.top();
  const double h = 1e-4 * top;
  if (rup.delta1_rupture_rad < top - 2 * h || !(br.d(top) > br.d(top - h))) {
    out.ok = true;
    out.dstar = rup.dstar_rupture;
    out.delta1 = rup.delta1_rupture_rad;
    out.bridge = rup.bridge;
    return out;
  }
  const double step = (br.limit() - top) / kContinuationSteps;
  double prev = top, dprev = br.d(top);
  double x = top + step, dx = br.d(x);
  int k = 1;
  while (k < kContinuationSteps && dx > dprev) {
    prev = x;
    dprev = dx;
    x = top + (++k) * step;
    dx = br.d(x);
  }
  if (!(dx < dprev)) {
    out.error = "no maximum of the continued branch at r = " + std::to_string(br.r) + ", u* = " +
                std::to_string(br.ustar);
    return out;
  }
  std::uintmax_t iters = 100;
  const auto res = boost::math::tools::brent_find_minima([&](double v) { return -br.d(v); },
                                                         std::max(top - h, prev - step), x,
                                                         std::numeric_limits<double>::digits / 2, iters);
  out.delta1 = res.first;
  out.bridge = br.at(out.delta1);
  out.dstar = out.bridge.dstar;
  out.ok = br.usable(out.bridge) && out.dstar > 0;
  if (!out.ok)
    out.error = "continued rupture failed at r = " + std::to_string(br.r) + ", u* = " + std::to_string(br.ustar);
  return out;
}

// delta1 of the contact bridge (d* = 0) on the stable branch from delta1_rupt, continued past
// 90 deg - theta if needed; negative if no contact is found. *dstar_end: d* at 90 deg - theta
// (or at delta1_rupt if that is already past it).
double contact_delta1(const Branch& br, double d1_rupt, double dstar_rupt, double* dstar_end) {
  const double top = br.top();
  const double from = std::max(d1_rupt, top);
  const double d_from = from == d1_rupt ? dstar_rupt : br.d(from);
  *dstar_end = d_from;
  if (d_from == -std::numeric_limits<double>::max()) return -1;
  auto f = [&](double d1) {
    const double v = br.d(d1);
    return v == -std::numeric_limits<double>::max() ? -1.0 : v;  // a failed solve counts as past contact
  };
  if (d_from <= 0) return root(f, d1_rupt, top, dstar_rupt, d_from);
  // Continued: scan upward for the first d* <= 0, then TOMS 748 on the last step.
  const double step = (br.limit() - top) / kContinuationSteps;
  double a = from, fa = d_from;
  for (int k = 1; k <= kContinuationSteps; ++k) {
    const double b = std::min(from + k * step, br.limit());
    const bridge::BridgeState s = br.at(b);
    if (!br.usable(s)) return -1;
    if (s.dstar <= 0) return root(f, a, b, fa, s.dstar);
    a = b;
    fa = s.dstar;
  }
  return -1;
}

}  // namespace

Column compute_column(double r, double theta_rad, double ustar, const std::vector<double>& s) {
  Column col;
  const Branch br{r, theta_rad, ustar, &col.solves};
  const Rupture rup = rupture_continued(br);
  if (!rup.ok) {
    col.error = rup.error;
    return col;
  }
  col.dstar_rupture = rup.dstar;
  col.delta1_rupture_rad = rup.delta1;
  const double d1c = contact_delta1(br, rup.delta1, rup.dstar, &col.dstar_end);
  if (!(d1c > 0)) {
    col.error = "no contact bridge on the (continued) stable branch at r = " + std::to_string(r) +
                ", u* = " + std::to_string(ustar);
    return col;
  }
  col.delta1_contact_rad = d1c;
  col.contact_admissible = d1c <= br.top();
  // s(delta1) is analytic and increasing on [delta1_rupt, delta1_contact]: nearly linear, so
  // TOMS 748 converges in a few solves. Brackets shrink as s ascends.
  const double dr = rup.dstar;
  auto s_of = [&](const bridge::BridgeState& b) { return std::sqrt(std::max(0.0, 1.0 - b.dstar / dr)); };
  col.values.resize(s.size());
  std::vector<std::size_t> order(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
  double lo = rup.delta1;
  for (std::size_t idx : order) {
    const double sk = s[idx];
    bridge::BridgeState b;
    if (sk <= 0) {
      b = rup.bridge;
    } else {
      double d1;
      if (sk >= 1) {
        d1 = d1c;
      } else {
        auto f = [&](double x) {
          const bridge::BridgeState bx = br.at(x);
          return (br.usable(bx) ? s_of(bx) : 1.0) - sk;
        };
        d1 = root(f, lo, d1c, -sk, 1.0 - sk);
      }
      b = br.at(d1);
      lo = d1;
    }
    // Admissible bridges must be real ones; continued values are interpolation support and only
    // need to be finite (V* may be <= 0 far past the admissible end).
    const bool admissible = b.delta1_rad <= br.top();
    if (!br.usable(b) || !std::isfinite(b.vstar) || !std::isfinite(b.fstar) ||
        (admissible && (!(b.vstar > 0) || !(b.fstar > 0)))) {
      col.error = "solver failed on the stable branch at r = " + std::to_string(r) + ", u* = " +
                  std::to_string(ustar) + ", s = " + std::to_string(sk);
      return col;
    }
    col.values[idx] = values_of(b);
  }
  col.ok = true;
  return col;
}

double contact_mean_filling_angle(double r, double theta_rad, double ustar) {
  const Column c = compute_column(r, theta_rad, ustar, {1.0});
  if (!c.ok) return -1;
  return 0.5 * (c.values[0][kDelta1] + c.values[0][kDelta2]);
}

}  // namespace pendular::tables::detail
