// Closed-form capillary-force models (paper Section 2.4 and Appendix 3) and their comparison with
// the Laplace-Young solution at the same (r, theta, V*, d*).
#pragma once

#include <array>
#include <string>

#include "bridge/state.h"

namespace pendular::bridge {

// Pitois et al. (paper Eq. 13): F* = cos(theta) (1 - 1/sqrt(1 + 2V*/(pi d*^2))), cylindrical
// (flat) profile, monosized spheres. Validity: r = 1, small volumes (V* <~ 1e-2), verified at
// theta = 10deg. Domain: theta_deg in [0, 90), vstar > 0, dstar >= 0 (d* = 0 gives cos(theta)).
// Error (of the evaluation, not of the model): a few ulp. Same for the other two models.
double pitois_fstar(double theta_deg, double vstar, double dstar) noexcept;

// Richefeu et al. (paper Eq. 14): F* = cos(theta)/sqrt(r) exp(-r d* / (0.9 sqrt(V*(1+r)/2))).
// Validity: d* below the rupture distance (1 + theta/2) V*^(1/3) (theta in rad, Lian's criterion,
// in units of R2 as used by the paper), polydisperse pairs. Domain: r >= 1, vstar > 0, dstar >= 0.
double richefeu_fstar(double r, double theta_deg, double vstar, double dstar) noexcept;

// Willett et al. 2000 (paper Eq. 26, coefficients f1..f4 of Willett's Appendix, theta in rad):
// F* = 2/(1+r) exp(f1 - f2 exp(f3 ln S+ + f4 ln^2 S+)), f_i polynomials in ln(V/R^3),
// V/R^3 = V*(1+r)^3/8 with R = 2R1R2/(R1+R2). Willett's S+ = S sqrt(R/V) uses the HALF separation
// S = d/2: S+ = (d*/2) sqrt(2/(V*(1+r))). (The paper's Appendix 3 prints S+ with the full d*; that
// variant is willett_fstar_paper_eq26 and under-predicts LY by 30-60% at S+ ~ 1, while the
// half-separation form agrees to < 1%: see docs/bridge.md.)
// Validity (as stated with the fit): theta < 50deg, V/R^3 <= 0.1 (we also require >= 1e-5, below
// which the cubic-in-ln V fits extrapolate), d* <= (1 + theta/2) V*^(1/3).
// d* = 0 is the limit S+ -> 0 (F* = 2/(1+r) exp(f1)). Domain: r >= 1, vstar > 0, dstar >= 0.
double willett_fstar(double r, double theta_deg, double vstar, double dstar) noexcept;
// Eq. (26) exactly as printed in the paper (S+ with the full distance d*).
double willett_fstar_paper_eq26(double r, double theta_deg, double vstar, double dstar) noexcept;

struct ModelError {
  std::string model;      // "pitois", "richefeu", "willett" (half-separation S+)
  double fstar = 0;       // model prediction
  double rel_err = 0;     // (model - LY) / LY
  bool in_validity_range = false;
  std::string validity;   // the model's stated validity range, human readable
};

struct CompareResult {
  Status status = Status::invalid_input;  // ok, invalid_input or no_bridge
  std::string field, message;
  double ustar = 0;     // suction of the stable LY bridge with volume V* at distance d*
  BridgeState bridge;   // that bridge (its vstar matches the request to ~1e-11 relative)
  std::array<ModelError, 3> models;
};
// Domain: r in [1, 1e3], theta_deg in [0, 90), vstar in (0, 1e3], dstar in [0, 1e3].
// no_bridge when no stable bridge with u* >= 0 has that volume at that distance (volume too large
// for u* >= 0, or below the rupture volume at that distance).
CompareResult compare(double r, double theta_deg, double vstar, double dstar,
                      const SolveOptions& opts = {});

// The inverse used by compare(): u* >= 0 such that the stable bridge at d* has volume V*.
// Bounded: <= 200 bisection/secant steps on log u*, each an at_distance() call.
struct InverseResult {
  Status status = Status::invalid_input;
  std::string field, message;
  double ustar = 0;
  BridgeState bridge;
};
InverseResult stable_bridge_with_volume(double r, double theta_deg, double vstar, double dstar,
                                        const SolveOptions& opts = {});

}  // namespace pendular::bridge
