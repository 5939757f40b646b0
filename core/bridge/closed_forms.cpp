#include "bridge/closed_forms.h"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

#include "bridge/branch.h"
#include "bridge/validate.h"

namespace pendular::bridge {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// Lian et al. (1993) rupture distance, used as the validity limit of the closed forms.
double lian_rupture(double theta_rad, double vstar) { return (1 + theta_rad / 2) * std::cbrt(vstar); }

// Willett's coefficient polynomials: each f_i = sum_k (a_k0 + a_k1 theta + a_k2 theta^2) (ln V)^k,
// theta in radians, V = V/R^3 with R = 2 R1 R2 / (R1 + R2). Coefficients of Willett et al. 2000
// (Langmuir 16:9396, Appendix), cross-checked against two independent implementations in
// circulation (see docs/bridge.md).
struct WillettF {
  double f1, f2, f3, f4;
};
WillettF willett_f(double theta, double lnv) {
  const double t = theta, t2 = theta * theta;
  const double l = lnv, l2 = lnv * lnv, l3 = l2 * lnv;
  WillettF f;
  f.f1 = (-0.44507 + 0.050832 * t - 1.1466 * t2) + (-0.1119 - 0.000411 * t - 0.1490 * t2) * l +
         (-0.012101 - 0.0036456 * t - 0.01255 * t2) * l2 +
         (-0.0005 - 0.0003505 * t - 0.00029076 * t2) * l3;
  f.f2 = (1.9222 - 0.57473 * t - 1.2918 * t2) + (-0.0668 - 0.1201 * t - 0.22574 * t2) * l +
         (-0.0013375 - 0.0068988 * t - 0.01137 * t2) * l2;
  f.f3 = (1.268 - 0.01396 * t - 0.23566 * t2) + (0.198 + 0.092 * t - 0.06418 * t2) * l +
         (0.02232 + 0.02238 * t - 0.009853 * t2) * l2 +
         (0.0008585 + 0.001318 * t - 0.00053 * t2) * l3;
  f.f4 = (-0.010703 + 0.073776 * t - 0.34742 * t2) + (0.03345 + 0.04543 * t - 0.09056 * t2) * l +
         (0.0018574 + 0.004456 * t - 0.006257 * t2) * l2;
  return f;
}

}  // namespace

double pitois_fstar(double theta_deg, double vstar, double dstar) noexcept {
  const double c = std::cos(theta_deg * kDeg);
  if (!(dstar > 0)) return c;  // d -> 0 limit
  return c * (1 - 1 / std::sqrt(1 + 2 * vstar / (std::numbers::pi * dstar * dstar)));
}

double richefeu_fstar(double r, double theta_deg, double vstar, double dstar) noexcept {
  const double lambda = 0.9 * std::sqrt(vstar * (1 + r) / 2) / r;
  return std::cos(theta_deg * kDeg) / std::sqrt(r) * std::exp(-dstar / lambda);
}

double willett_fstar_paper_eq26(double r, double theta_deg, double vstar, double dstar) noexcept {
  const double vr = vstar * (1 + r) * (1 + r) * (1 + r) / 8;  // V / R^3
  const WillettF f = willett_f(theta_deg * kDeg, std::log(vr));
  const double pre = 2 / (1 + r);
  if (!(dstar > 0)) return pre * std::exp(f.f1);  // S+ -> 0: the inner exponential vanishes
  const double ls = std::log(dstar * std::sqrt(2 / (vstar * (1 + r))));
  const double inner = std::exp(std::min(700.0, f.f3 * ls + f.f4 * ls * ls));
  return pre * std::exp(f.f1 - f.f2 * inner);
}

double willett_fstar(double r, double theta_deg, double vstar, double dstar) noexcept {
  return willett_fstar_paper_eq26(r, theta_deg, vstar, dstar / 2);
}

InverseResult stable_bridge_with_volume(double r, double theta_deg, double vstar, double dstar,
                                        const SolveOptions& opts) {
  InverseResult out;
  auto reject = [&](const std::optional<InputError>& e) {
    if (!e) return false;
    out.status = Status::invalid_input;
    out.field = e->field;
    out.message = e->message;
    return true;
  };
  if (reject(validate_r(r)) || reject(validate_theta_deg(theta_deg)) || reject(validate_vstar(vstar)) ||
      reject(validate_dstar(dstar)) || reject(validate_options(opts)))
    return out;

  // V(u*) of the stable bridge at fixed d* decreases with u*, and beyond u*_max(d*) (where d* is
  // the rupture distance) there is no bridge. P(u) = "a stable bridge exists and V(u) > V*" is
  // therefore monotone (true then false): bisect on it, then polish with TOMS 748 where both ends
  // have bridges. Every loop is bounded.
  int calls = 0;
  auto eval = [&](double u, AtDistanceResult& a) {
    ++calls;
    a = at_distance(r, theta_deg, u, dstar, opts);
    return a.status == Status::ok;
  };
  // The set of u* with a stable bridge at d* is an interval [u_min, u_max] (u_min > 0 when even the
  // fullest stable bridge at u* = 0 is farther apart than d*, e.g. large theta at small d*); V*
  // decreases along it. Find a point of it on a coarse log grid first.
  const double grid[] = {0, 1e-4, 1e-3, 1e-2, 1e-1, 1, 10, 100, 1e3, 1e4, 1e5, 1e6};
  constexpr int kG = sizeof grid / sizeof grid[0];
  int k = -1;
  AtDistanceResult ak;
  for (int i = 0; i < kG && k < 0; ++i)
    if (eval(grid[i], ak)) k = i;
  if (k < 0) {
    out.status = Status::no_bridge;
    out.message = "no stable bridge at d* = " + num(dstar) + " for any u* in [0, 1e6]";
    return out;
  }
  double lo = 0, hi = 0;
  AtDistanceResult alo, ahi;
  bool hi_ok = false;
  if (ak.bridge.vstar > vstar) {
    lo = grid[k];
    alo = ak;
    hi = 2e6;
    for (int i = k + 1; i < kG; ++i) {  // upward: the first u with P false
      hi_ok = eval(grid[i], ahi);
      hi = grid[i];
      if (!hi_ok || ahi.bridge.vstar <= vstar) break;
      lo = hi;
      alo = ahi;
      if (i == kG - 1) {
        out.status = Status::no_bridge;
        out.message = "V* = " + num(vstar) + " is below the stable volume at u* = 1e6, d* = " + num(dstar);
        return out;
      }
    }
  } else {
    // Too small already at the first u* with a bridge: the volume grows as u* decreases to u_min.
    if (k == 0) {
      out.status = Status::no_bridge;
      out.message = "V* = " + num(vstar) + " exceeds the largest stable volume at d* = " + num(dstar) +
                    " for u* >= 0 (V* = " + num(ak.bridge.vstar) + " at u* = 0)";
      return out;
    }
    double a = grid[k - 1], b = grid[k];  // a: no bridge, b: bridge
    AtDistanceResult ab = ak;
    for (int i = 0; i < 80 && b - a > 1e-14 * b; ++i) {
      const double m = a > 0 ? std::sqrt(a * b) : 0.5 * b;
      AtDistanceResult t;
      if (eval(m, t)) {
        b = m;
        ab = t;
      } else {
        a = m;
      }
    }
    if (ab.bridge.vstar < vstar) {
      out.status = Status::no_bridge;
      out.message = "V* = " + num(vstar) + " exceeds the largest stable volume at d* = " + num(dstar) +
                    " for u* >= 0 (V* = " + num(ab.bridge.vstar) + " at u* = " + num(b) + ")";
      return out;
    }
    lo = b;
    alo = ab;
    hi = grid[k];
    ahi = ak;
    hi_ok = true;
  }
  // Bisection (geometric when lo > 0) on P.
  for (int i = 0; i < 120; ++i) {
    if (hi_ok && hi - lo <= 1e-3 * hi) break;
    if (!hi_ok && hi - lo <= 1e-15 * hi) break;
    const double mid = lo > 0 ? std::sqrt(lo * hi) : 0.5 * hi;
    if (!(mid > lo && mid < hi)) break;
    AtDistanceResult t;
    const bool ok = eval(mid, t);
    if (ok && t.bridge.vstar > vstar) {
      lo = mid;
      alo = t;
    } else {
      hi = mid;
      ahi = t;
      hi_ok = ok;
    }
  }
  if (hi_ok) {
    // Both ends have stable bridges: polish V(u) = V* (to ~1e-13 relative in u).
    std::uintmax_t iters = 60;
    auto f = [&](double u) {
      AtDistanceResult t;
      return eval(u, t) ? t.bridge.vstar - vstar : -vstar;
    };
    const auto res = boost::math::tools::toms748_solve(
        f, lo, hi, alo.bridge.vstar - vstar, ahi.bridge.vstar - vstar,
        boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 8), iters);
    const double u = 0.5 * (res.first + res.second);
    AtDistanceResult t;
    if (eval(u, t)) {
      out.status = Status::ok;
      out.ustar = u;
      out.bridge = t.bridge;
      return out;
    }
  }
  // The root sits at the rupture edge: accept only if the volume matches there.
  if (std::abs(alo.bridge.vstar - vstar) <= 1e-9 * vstar) {
    out.status = Status::ok;
    out.ustar = lo;
    out.bridge = alo.bridge;
    return out;
  }
  out.status = Status::no_bridge;
  out.message = "V* = " + num(vstar) + " is below the smallest stable volume at d* = " + num(dstar) +
                " (about " + num(alo.bridge.vstar) + ", at rupture for u* = " + num(lo) + ")";
  return out;
}

CompareResult compare(double r, double theta_deg, double vstar, double dstar,
                      const SolveOptions& opts) {
  CompareResult out;
  const InverseResult inv = stable_bridge_with_volume(r, theta_deg, vstar, dstar, opts);
  out.status = inv.status;
  out.field = inv.field;
  out.message = inv.message;
  if (inv.status != Status::ok) return out;
  out.ustar = inv.ustar;
  out.bridge = inv.bridge;
  const double theta = theta_deg * kDeg;
  const double f_ly = inv.bridge.fstar;
  const double d_rupt = lian_rupture(theta, vstar);
  const double vr = vstar * (1 + r) * (1 + r) * (1 + r) / 8;
  auto fill = [&](ModelError& m, const char* name, double f, bool valid, std::string validity) {
    m.model = name;
    m.fstar = f;
    m.rel_err = (f - f_ly) / f_ly;
    m.in_validity_range = valid;
    m.validity = std::move(validity);
  };
  fill(out.models[0], "pitois", pitois_fstar(theta_deg, vstar, dstar),
       r == 1.0 && vstar <= 1e-2 && dstar <= d_rupt,
       "r = 1, V* <= 1e-2, d* <= (1 + theta/2) V*^(1/3); flat-profile assumption");
  fill(out.models[1], "richefeu", richefeu_fstar(r, theta_deg, vstar, dstar), dstar <= d_rupt,
       "d* <= (1 + theta/2) V*^(1/3) (Lian rupture distance); any r");
  fill(out.models[2], "willett", willett_fstar(r, theta_deg, vstar, dstar),
       theta_deg < 50 && vr >= 1e-5 && vr <= 0.1 && dstar <= d_rupt,
       "theta < 50 deg, 1e-5 <= V/R^3 = V*(1+r)^3/8 <= 0.1, d* <= (1 + theta/2) V*^(1/3)");
  return out;
}

}  // namespace pendular::bridge
