// The `fast` solver: closed-form profile from the first integral, quadrature in the tangent angle.
//
// With alpha the tangent angle (zeta' = tan alpha), Eq. (6) reads zeta cos(alpha) + (u*/2) zeta^2 = C,
// so zeta(alpha) = 2C / (cos(alpha) + sqrt(cos^2(alpha) + 2 u* C)). Eq. (5) gives zeta'' > 0, so alpha
// increases monotonically from alpha0 = delta1 + theta - 90deg (<= 0) through the neck (alpha = 0) to
// alphaf = 90deg - delta2 - theta (>= 0): alpha is a global, singularity-free parameter, no split at the
// neck is needed (a quadrature in zeta would have 1/sqrt singularities at the neck and ends).
// dz/dalpha = zeta cos(alpha) / (cos(alpha) + u* zeta) (also = cos(alpha) ds/dalpha, arc length s).
#pragma once

#include "bridge/state.h"

namespace pendular::bridge {

// Domain: validated inputs (radians), rel_tol in [1e-15, 1e-3]. Error: see solve().
BridgeState solve_fast(double r, double theta_rad, double ustar, double delta1_rad, double rel_tol);

// z(alpha) along the fast profile: axial distance from the small contact line to the point with
// tangent angle alpha_rad in [alpha0, alphaf]. Returns NaN only if alpha_rad is outside that range.
double fast_axial_position(double r, double theta_rad, double ustar, double delta1_rad,
                           double delta2_rad, double alpha_rad, double rel_tol);

}  // namespace pendular::bridge
