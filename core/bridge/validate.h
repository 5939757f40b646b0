// Input validation for the bridge API, returning field-naming errors (for the RPC layer).
// Every check rejects NaN and infinities. No function here throws.
#pragma once

#include <optional>
#include <string>

#include "bridge/state.h"

namespace pendular::bridge {

// r = R2/R1: finite, r >= 1 and r <= 1e3 (beyond that the small sphere is a point for any
// practical purpose and the quadrature tolerances are not tested).
std::optional<InputError> validate_r(double r);
// theta_deg in [0, 90).
std::optional<InputError> validate_theta_deg(double theta_deg);
// ustar in [0, 1e6].
std::optional<InputError> validate_ustar(double ustar);
// delta1_deg in (0, 90 - theta_deg]; theta_deg must already be valid.
std::optional<InputError> validate_delta1_deg(double delta1_deg, double theta_deg);
// dstar in [0, 1e3].
std::optional<InputError> validate_dstar(double dstar);
// vstar in (0, 1e3].
std::optional<InputError> validate_vstar(double vstar);
// Sweep size n in [2, 100000].
std::optional<InputError> validate_n(long long n);
// Options: dz in [1e-8, 1e-1] (reference cost ~ z_f / dz steps, <= 2e9), stop_factor in [1, 1.1], rel_tol in [1e-18, 1e-3], max_steps >= 0.
std::optional<InputError> validate_options(const SolveOptions& opts);

// Combined checks in the order the fields appear in the call.
std::optional<InputError> validate_solve_inputs(double r, double theta_deg, double ustar,
                                                double delta1_deg, const SolveOptions& opts = {});
std::optional<InputError> validate_branch_inputs(double r, double theta_deg, double ustar,
                                                 const SolveOptions& opts = {});

}  // namespace pendular::bridge
