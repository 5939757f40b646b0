// solve(r, theta, u*, delta1): one Laplace-Young capillary bridge (paper Section 2.1).
#pragma once

#include <vector>

#include "bridge/state.h"

namespace pendular::bridge {

// Domain: r in [1, 1e3], theta_deg in [0, 90), ustar in [0, 1e6], delta1_deg in (0, 90 - theta_deg];
// invalid input returns status invalid_input with `field`/`message` set (never throws, never NaN).
// Method::fast (default): relative error <= 1e-10 on every output over r in [1, 20],
//   u* in [0, 2e4], theta in [0, 89] (absolute 1e-14 on d* and V* near zero), measured against
//   Method::arclength in tests and bridge_bench (observed <= 5e-13; ~1.6e-9 at the far corners of
//   the validated domain, r = 1000 with u* = 1e5). ~0.4 us median.
// Method::reference: the paper's scheme, first order in dz; faithful including its failure modes
//   (e.g. stopping after one step on very steep profiles, which yields V* < 0).
// Method::arclength: independent check; max error ~100 rel_tol (8e-11 at rel_tol 1e-12), ~0.3 ms.
BridgeState solve(double r, double theta_deg, double ustar, double delta1_deg,
                  const SolveOptions& opts = {});

// Same, angles in radians, no validation (callers that already validated, e.g. branch searches).
BridgeState solve_rad(double r, double theta_rad, double ustar, double delta1_rad,
                      const SolveOptions& opts = {});

// Profile samples of the fast solution, for plotting and invariant tests.
struct ProfilePoint {
  double z = 0;      // axial position from the small sphere's contact line
  double zeta = 0;   // profile radius
  double slope = 0;  // d zeta / dz = tan(alpha)
  double alpha_rad = 0;  // tangent angle
};
// n >= 2 points equally spaced in the tangent angle from the small to the large contact line.
// Domain as solve(); on invalid input or no solution returns an empty vector.
// Error: z to the fast solver's accuracy; zeta, slope exact to rounding given alpha.
std::vector<ProfilePoint> profile(double r, double theta_deg, double ustar, double delta1_deg,
                                  int n, double rel_tol = 1e-12);

}  // namespace pendular::bridge
