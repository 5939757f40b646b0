// The accuracy contract of the bridge solvers, stated the way Boost.Math states the error of its
// special functions: a domain, and for each output a bound that the tests and the benchmark check.
//
// For an output x of a BridgeState computed with method m, the stated bound is
//
//     |x_computed - x_exact| <= error_bound(s, m, options, x)
//                             = eps_m(s) * scale(s, x)  [+ the delta2 conditioning term, see below]
//
// where scale(s, x) is a natural magnitude of x taken from the same state, so that outputs that
// go to zero are bounded in a mixed absolute/relative sense (Boost.Math's "relative to the
// magnitude of the terms", not relative to a value that cancels):
//
//   zf, d*          max(zf, neck radius)        d* -> 0 at contact; zf -> 0 for r = 1 at delta1 = 90 - theta
//   V*              V* + the two cap volumes    V* is the profile's volume minus the caps (Eq. 8)
//   pi_rr, pi_zz    S*                          2 pi_rr + pi_zz = S* (Eq. 11), each in [0, S*]
//   E*              S* + |u* V*| + cos(theta) (cap_area1 + cap_area2)   the terms of Eq. (12)
//   delta2          delta2                      relative, times the conditioning below
//   every other     |x|                         (F*, S*, neck, contact radii and wetted areas)
//
// delta2 solves G(delta2) = C (Eq. 6 at the large contact line), G' = sin(2 delta2 + theta) +
// (u*/2) sin(2 delta2). Where G' -> 0 (theta = 0, delta2 -> 90 deg) the root is ill-conditioned
// whatever the method: a relative error e in C moves delta2 by e C / G'. The bound on delta2 is
// therefore eps (1 + kappa) delta2 with kappa = C / (delta2 |G'|), and the outputs that depend on
// delta2 through the large sphere's cap (d*, V*, E*, cap_area2, contact_radius2) carry that error
// times their derivative in delta2 on top of eps * scale.
//
// eps by method (the basis: `bridge_bench --contract`, docs/bridge.md, "Accuracy contract"):
//   fast, rel_tol <= 1e-10 (the default)   1e-12 in the core domain r <= 20, u* <= 2e4;
//                                          1e-9 elsewhere in the solver's domain (r <= 1000, u* <= 1e6).
//                                          A looser rel_tol scales both by rel_tol / 1e-10.
//   arclength, rel_tol t                   max(1000 t, 1e-13) + 1e-14 / sin(delta1 + theta): the RK7(8)
//                                          integration starts where the profile is nearly vertical and
//                                          loses accuracy as delta1 + theta -> 0. delta2 has in addition
//                                          an absolute floor of 1e-16 rad (event location).
//   reference                              none: the paper's first-order scheme, kept for comparison;
//                                          its error is measured (docs/bridge.md), not bounded
//                                          (error_bound returns +inf).
// Each eps is at least ten times the largest error the contract benchmark has seen in that domain.
// The bounds hold for inputs in the validated domain (validate.h) and for states with status ok.
#pragma once

#include <span>

#include "bridge/state.h"

namespace pendular::bridge {

enum class Output {
  zf,
  dstar,
  vstar,
  fstar,
  sstar,
  pi_rr,
  pi_zz,
  delta2,
  neck_radius,
  estar,
  cap_area1,
  cap_area2,
  contact_radius1,
  contact_radius2,
};

// Every output, in declaration order.
std::span<const Output> all_outputs() noexcept;
const char* to_string(Output o) noexcept;

// The output's value in s.
double value(const BridgeState& s, Output o) noexcept;
// The natural magnitude the bound of o is relative to (see the table above); > 0 for ok states.
double scale(const BridgeState& s, Output o) noexcept;

// Whether (r, u*) lies in the core domain, where the fast method's contract is tightest.
bool in_core_domain(double r, double ustar) noexcept;

// eps_m(s): the relative bound of method `options.method` for state s.
double contract_eps(const BridgeState& s, const SolveOptions& options) noexcept;

// The stated bound on |computed - exact| for output o of state s (computed by options.method).
double error_bound(const BridgeState& s, const SolveOptions& options, Output o) noexcept;

}  // namespace pendular::bridge
