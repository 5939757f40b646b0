// Public API of the Laplace-Young capillary bridge solver (namespace pendular::bridge).
//
//   BridgeState      solve(r, theta_deg, ustar, delta1_deg, SolveOptions)      -- solve.h
//   std::vector<ProfilePoint> profile(r, theta_deg, ustar, delta1_deg, n)       -- solve.h
//   RuptureResult    rupture(r, theta_deg, ustar, SolveOptions)                 -- branch.h
//   AtDistanceResult at_distance(r, theta_deg, ustar, dstar, SolveOptions)      -- branch.h
//   AtDistanceResult contact(r, theta_deg, ustar, SolveOptions)                 -- branch.h
//   SweepResult      sweep(r, theta_deg, ustar, n, SolveOptions)                -- branch.h
//   double pitois_fstar / richefeu_fstar / willett_fstar / willett_fstar_paper_eq26 -- closed_forms.h
//   CompareResult    compare(r, theta_deg, vstar, dstar, SolveOptions)          -- closed_forms.h
//   InverseResult    stable_bridge_with_volume(r, theta_deg, vstar, dstar)      -- closed_forms.h
//   std::optional<InputError> validate_*(...)                                   -- validate.h
//
// Units: every quantity is dimensionless (lengths / R2 with R2 the larger radius, r = R2/R1 >= 1,
// u* = u_c R2 / gamma, F* = F / (2 pi gamma R2)); angles are degrees at this API (names *_deg),
// radians inside states (names *_rad). No function throws, returns NaN or loops unboundedly.
#pragma once

#include "bridge/branch.h"
#include "bridge/closed_forms.h"
#include "bridge/delta2.h"
#include "bridge/solve.h"
#include "bridge/state.h"
#include "bridge/validate.h"
