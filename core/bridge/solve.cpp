#include "bridge/solve.h"

#include <cmath>
#include <numbers>

#include "bridge/arclength.h"
#include "bridge/delta2.h"
#include "bridge/fast.h"
#include "bridge/reference.h"
#include "bridge/validate.h"

namespace pendular::bridge {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

BridgeState solve_rad(double r, double theta, double ustar, double d1, const SolveOptions& o) {
  switch (o.method) {
    case Method::reference:
      return solve_reference(r, theta, ustar, d1, o.dz, o.stop_factor, o.max_steps);
    case Method::arclength:
      return solve_arclength(r, theta, ustar, d1, o.rel_tol, o.max_steps);
    case Method::fast:
    default:
      return solve_fast(r, theta, ustar, d1, o.rel_tol);
  }
}

BridgeState solve(double r, double theta_deg, double ustar, double delta1_deg,
                  const SolveOptions& opts) {
  if (auto e = validate_solve_inputs(r, theta_deg, ustar, delta1_deg, opts)) {
    BridgeState b;
    b.status = Status::invalid_input;
    b.field = e->field;
    b.message = e->message;
    return b;
  }
  // delta1 = 90 - theta exactly must stay admissible after the conversion to radians.
  const double theta = theta_deg * kDeg;
  double d1 = delta1_deg * kDeg;
  if (d1 + theta > std::numbers::pi / 2) d1 = std::numbers::pi / 2 - theta;
  return solve_rad(r, theta, ustar, d1, opts);
}

std::vector<ProfilePoint> profile(double r, double theta_deg, double ustar, double delta1_deg,
                                  int n, double rel_tol) {
  std::vector<ProfilePoint> pts;
  SolveOptions o;
  o.rel_tol = rel_tol;
  if (n < 2 || n > 100000) return pts;
  const BridgeState b = solve(r, theta_deg, ustar, delta1_deg, o);
  if (!b.ok()) return pts;
  const double theta = b.theta_rad, d1 = b.delta1_rad, d2 = b.delta2_rad, c = b.fstar;
  const double a0 = d1 + theta - std::numbers::pi / 2, af = std::numbers::pi / 2 - d2 - theta;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = (i == n - 1) ? af : a0 + (af - a0) * i / (n - 1);
    const double z = (i == 0) ? 0.0 : fast_axial_position(r, theta, ustar, d1, d2, a, rel_tol);
    const double w = std::cos(a);
    ProfilePoint p;
    p.alpha_rad = a;
    p.zeta = 2 * c / (w + std::sqrt(w * w + 2 * ustar * c));
    p.slope = std::tan(a);
    p.z = z;
    pts.push_back(p);
  }
  return pts;
}

}  // namespace pendular::bridge
