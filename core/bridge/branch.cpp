#include "bridge/branch.h"

#include <algorithm>
#include <array>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

#include "bridge/solve.h"
#include "bridge/validate.h"

namespace pendular::bridge {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kGrid = 72;  // log-spaced delta1 grid for bracketing the maximum of d*(delta1)

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// d*(delta1) as a plain function; a failed solve counts as "no bridge" (-huge) so that maxima and
// brackets never pick it.
struct DistanceCurve {
  double r, theta, ustar;
  SolveOptions opts;
  BridgeState at(double d1) const { return solve_rad(r, theta, ustar, d1, opts); }
  double d(double d1) const {
    const BridgeState b = at(d1);
    return b.ok() ? b.dstar : -std::numeric_limits<double>::max();
  }
  double top() const { return std::numbers::pi / 2 - theta; }
};

// Grid from 1e-7 (90deg - theta) to 90deg - theta, geometric: at large u* the physical bridges, and
// the maximum of d*, sit at delta1 of a fraction of a degree; at small u* at tens of degrees.
std::array<double, kGrid> grid(double top) {
  std::array<double, kGrid> g{};
  for (int i = 0; i < kGrid; ++i) g[i] = top * std::pow(10.0, -7.0 + 7.0 * i / (kGrid - 1));
  g[kGrid - 1] = top;
  return g;
}

RuptureResult rupture_rad(const DistanceCurve& dc) {
  RuptureResult out;
  const auto g = grid(dc.top());
  std::array<double, kGrid> dv{};
  int best = -1;
  for (int i = 0; i < kGrid; ++i) {
    const BridgeState b = dc.at(g[i]);
    dv[i] = b.ok() ? b.dstar : -std::numeric_limits<double>::max();
    if (b.ok() && b.physical && (best < 0 || dv[i] > dv[best])) best = i;
  }
  if (best < 0) {
    out.status = Status::no_bridge;
    out.message = "no physical bridge for any delta1 in (0, 90 - theta]";
    return out;
  }
  // Refine the maximum on the bracket of grid neighbours: Brent's minimisation of -d*(delta1) in
  // log(delta1) (the grid is geometric). Location to ~sqrt(eps) relative; the value, at a quadratic
  // maximum, to ~eps.
  const double lo = std::log(g[std::max(0, best - 1)]);
  const double hi = std::log(g[std::min(kGrid - 1, best + 1)]);
  std::uintmax_t iters = 100;
  const auto res = boost::math::tools::brent_find_minima(
      [&](double x) { return -dc.d(std::exp(x)); }, lo, hi, std::numeric_limits<double>::digits / 2,
      iters);
  double d1 = std::exp(res.first);
  if (-res.second < dv[best]) d1 = g[best];  // never worse than the grid
  out.bridge = dc.at(d1);
  out.delta1_rupture_rad = d1;
  out.dstar_rupture = out.bridge.dstar;
  out.status = Status::ok;
  return out;
}

// Stable bridge at distance d: d*(delta1) = d on [delta1_rupt, 90 - theta], where d* falls from
// d*_rupt. The first grid crossing after rupture is bracketed, then TOMS 748 (bounded iterations).
AtDistanceResult at_distance_rad(const DistanceCurve& dc, double dstar) {
  AtDistanceResult out;
  const RuptureResult rup = rupture_rad(dc);
  if (rup.status != Status::ok) {
    out.status = Status::no_bridge;
    out.message = "no bridge: " + rup.message;
    return out;
  }
  out.dstar_rupture = rup.dstar_rupture;
  if (dstar > rup.dstar_rupture) {
    out.status = Status::no_bridge;
    out.message = "no bridge: beyond rupture at d*_rupt = " + num(rup.dstar_rupture) + " (d* = " +
                  num(dstar) + ")";
    return out;
  }
  const double top = dc.top();
  double a = rup.delta1_rupture_rad, fa = rup.dstar_rupture - dstar;
  if (fa == 0) {
    out.bridge = rup.bridge;
    out.status = Status::ok;
    return out;
  }
  // Scan upward from rupture in 24 geometric steps to 90 - theta for the first sign change (the
  // stable branch is short at large u*, where rupture and contact are both at small delta1).
  double b = a, fb = fa;
  bool found = false;
  for (int i = 1; i <= 24 && !found; ++i) {
    const double x = (i == 24) ? top : rup.delta1_rupture_rad *
                                           std::pow(top / rup.delta1_rupture_rad, i / 24.0);
    const double fx = dc.d(x) - dstar;
    if (fx <= 0) {
      b = x;
      fb = fx;
      found = true;
    } else {
      a = x;
      fa = fx;
    }
  }
  if (!found) {
    out.status = Status::no_bridge;
    out.message = "no bridge: the stable branch does not reach d* = " + num(dstar) +
                  " (its smallest distance, at delta1 = 90 - theta, is " + num(fa + dstar) + ")";
    return out;
  }
  if (fb == 0) {
    a = b;
  } else {
    std::uintmax_t iters = 200;
    const auto r = boost::math::tools::toms748_solve(
        [&](double x) { return dc.d(x) - dstar; }, a, b, fa, fb,
        boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 2), iters);
    a = 0.5 * (r.first + r.second);
  }
  out.bridge = dc.at(a);
  if (!out.bridge.ok()) {
    out.status = Status::no_bridge;
    out.message = "no bridge: solver failed on the stable branch: " + out.bridge.message;
    return out;
  }
  if (!(out.bridge.vstar > 0)) {
    out.status = Status::no_bridge;
    out.message = "no bridge: the stable configuration at d* = " + num(dstar) +
                  " has V* <= 0 (non-physical)";
    return out;
  }
  out.status = Status::ok;
  return out;
}

template <class R>
bool reject(R& out, const std::optional<InputError>& e) {
  if (!e) return false;
  out.status = Status::invalid_input;
  out.field = e->field;
  out.message = e->message;
  return true;
}

}  // namespace

const char* to_string(Stability s) noexcept {
  switch (s) {
    case Stability::stable: return "stable";
    case Stability::unstable: return "unstable";
    case Stability::non_physical: return "non_physical";
    case Stability::no_solution: return "no_solution";
  }
  return "unknown";
}

RuptureResult rupture(double r, double theta_deg, double ustar, const SolveOptions& opts) {
  RuptureResult out;
  if (reject(out, validate_branch_inputs(r, theta_deg, ustar, opts))) return out;
  return rupture_rad(DistanceCurve{r, theta_deg * kDeg, ustar, opts});
}

AtDistanceResult at_distance(double r, double theta_deg, double ustar, double dstar,
                             const SolveOptions& opts) {
  AtDistanceResult out;
  if (reject(out, validate_branch_inputs(r, theta_deg, ustar, opts))) return out;
  if (reject(out, validate_dstar(dstar))) return out;
  return at_distance_rad(DistanceCurve{r, theta_deg * kDeg, ustar, opts}, dstar);
}

AtDistanceResult contact(double r, double theta_deg, double ustar, const SolveOptions& opts) {
  return at_distance(r, theta_deg, ustar, 0.0, opts);
}

SweepResult sweep(double r, double theta_deg, double ustar, int n, const SolveOptions& opts) {
  SweepResult out;
  if (reject(out, validate_branch_inputs(r, theta_deg, ustar, opts))) return out;
  if (reject(out, validate_n(n))) return out;
  const DistanceCurve dc{r, theta_deg * kDeg, ustar, opts};
  const RuptureResult rup = rupture_rad(dc);
  if (rup.status == Status::ok) {
    out.dstar_rupture = rup.dstar_rupture;
    out.delta1_rupture_rad = rup.delta1_rupture_rad;
  }
  out.points.resize(static_cast<std::size_t>(n));
  const double top = dc.top();
  for (int i = 0; i < n; ++i) {
    SweepPoint& p = out.points[static_cast<std::size_t>(i)];
    p.bridge = dc.at(top * (i + 1) / n);
    if (!p.bridge.ok()) p.label = Stability::no_solution;
    else if (!p.bridge.physical) p.label = Stability::non_physical;
    else if (rup.status == Status::ok && p.bridge.delta1_rad >= rup.delta1_rupture_rad)
      p.label = Stability::stable;
    else p.label = Stability::unstable;
  }
  out.status = Status::ok;
  return out;
}

}  // namespace pendular::bridge
