// The paper's explicit scheme (Eqs. 3-5), as in its published implementation:
//   zeta_{i+1} = zeta_i + dz zeta'_i + dz^2/2 zeta''_i            (Eq. 3)
//   zeta'_0 = -1/tan(delta1 + theta), zeta'_{i+1} = (zeta_{i+1} - zeta_i)/dz + dz/2 zeta''_i   (Eq. 4)
//   zeta''_i = (1 + zeta'_i^2)/zeta_i + u* (1 + zeta'_i^2)^(3/2)   (Eq. 5)
// iterated while zeta_i < stop_factor * sin(delta2) (published: 1.00001); z_f = f dz; the integrals are
// rectangle sums over i = 1..f (Eqs. 8, 21, 24). Its zeta' update is an Euler step, so the scheme is
// first order in dz; the stop_factor adds a bias of ~ (stop_factor - 1) sin(delta2) / zeta_f' in z_f.
// Faithful failure modes are kept (e.g. on very steep starts one step can overshoot the stop level,
// giving a one-step profile with V* < 0). delta2 comes from delta2_physical() (the published code
// uses a bracketing root finder on [0, 90deg], which finds the same root for valid input).
#pragma once

#include "bridge/state.h"

namespace pendular::bridge {

// Domain: validated inputs (radians), dz > 0, stop_factor >= 1, max_steps (0 = 20/dz + 10).
// Cost: z_f / dz steps (a few ns each). Status step_limit / diverged instead of hanging or NaN.
BridgeState solve_reference(double r, double theta_rad, double ustar, double delta1_rad, double dz,
                            double stop_factor, long long max_steps);

}  // namespace pendular::bridge
