// Independent check solver: the arc-length form of Laplace-Young,
//   dz/ds = cos(psi), drho/ds = sin(psi), dpsi/ds = u* + cos(psi)/rho
// (psi = tangent angle; dpsi/ds is the meridian curvature zeta''/(1+zeta'^2)^(3/2), which Eq. 2 gives as
// u* + 1/(zeta sqrt(1+zeta'^2)) = u* + cos(psi)/rho), with V, S, pi_rr, pi_zz carried as extra
// components, integrated by Boost.Odeint's Runge-Kutta-Fehlberg 7(8) in long double.
// It does NOT use Eq. (6) nor delta2_physical(): the end is the event where the profile meets a unit
// sphere at contact angle theta, rho = cos(theta + psi) with psi >= 0, located by bisection on the
// last step; delta2 = 90deg - theta - psi_f. So it checks the first integral and the root choice too.
#pragma once

#include "bridge/state.h"

namespace pendular::bridge {

// Domain: validated inputs (radians), rel_tol in [1e-18, 1e-3]. Error: up to ~100 rel_tol relative
// (bench: 6e-7 at 1e-8, 8e-11 at 1e-12); at 1e-15 it agrees with `fast` to ~1e-15 on typical
// bridges. Cost: 0.2-0.5 ms. Bounded at max_steps (0 = 200000) accepted steps.
BridgeState solve_arclength(double r, double theta_rad, double ustar, double delta1_rad,
                            double rel_tol, long long max_steps = 0);

}  // namespace pendular::bridge
