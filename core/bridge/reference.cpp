#include "bridge/reference.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bridge/delta2.h"
#include "bridge/detail.h"

namespace pendular::bridge {

BridgeState solve_reference(double r, double theta, double ustar, double d1, double dz,
                            double stop_factor, long long max_steps) {
  BridgeState b;
  const double c = force_constant(r, theta, ustar, d1);
  // The published code sets delta2 = delta1 for r = 1 and root-finds otherwise.
  const double d2 = (r == 1.0) ? d1 : delta2_physical(theta, ustar, c);
  if (!(d2 > 0)) {
    b.status = Status::no_delta2_root;
    b.message = "Eq. (6) has no root delta2 in (0, 90 - theta]";
    return b;
  }
  if (max_steps <= 0) max_steps = static_cast<long long>(20.0 / dz) + 10;
  const double stop = stop_factor * std::sin(d2);
  double zeta = std::sin(d1) / r;
  double zp = -1.0 / std::tan(d1 + theta);
  double neck = zeta;
  double sv = 0, ss = 0, srr = 0, szz = 0;
  long long steps = 0;
  const double half_dz2 = 0.5 * dz * dz, half_dz = 0.5 * dz;
  while (zeta < stop) {
    if (steps >= max_steps) {
      b.status = Status::step_limit;
      b.message = "reference scheme: step limit reached before the large sphere";
      b.work = steps;
      return b;
    }
    const double q = 1 + zp * zp;
    const double zpp = q / zeta + ustar * q * std::sqrt(q);
    const double zn = zeta + dz * zp + half_dz2 * zpp;
    zp = (zn - zeta) / dz + half_dz * zpp;
    zeta = zn;
    ++steps;
    if (!(zeta > 0) || !std::isfinite(zeta) || !std::isfinite(zp)) {
      b.status = Status::diverged;
      b.message = "reference scheme: profile diverged (zeta <= 0 or non-finite)";
      b.work = steps;
      return b;
    }
    neck = std::min(neck, zeta);
    const double root = std::sqrt(1 + zp * zp);
    sv += zeta * zeta;
    ss += zeta * root;
    srr += zeta / root;
    szz += zeta * zp * zp / root;
  }
  const double pi = std::numbers::pi;
  detail::fill_state<double>(b, r, theta, ustar, d1, d2, c, dz * static_cast<double>(steps),
                             pi * sv * dz, 2 * pi * ss * dz, pi * srr * dz, 2 * pi * szz * dz, neck);
  b.work = steps;
  return b;
}

}  // namespace pendular::bridge
