// Bridge state, solver options and error types shared by every bridge module.
// All quantities are dimensionless (lengths / R2, pressure u_c R2 / gamma,
// force / (2 pi gamma R2), energy / (gamma R2^2)), as in the paper's Section 2.
#pragma once

#include <string>

namespace pendular::bridge {

// Identity of the solver's results. Anything built from them (bridge tables,
// their cache keys) records it; bump it whenever a change moves any output.
inline constexpr const char* kSolverVersion = "bridge-fast-1";

// Which solver computes the profile.
enum class Method {
  fast,       // closed-form first integral (Eq. 6) + adaptive Gauss-Kronrod in the tangent angle
  reference,  // the paper's explicit Taylor/finite-difference scheme, Eqs. (3)-(5)
  arclength,  // arc-length ODE, adaptive RK7(8) in long double, event at the sphere (independent check)
};

// Why a computation produced (or did not produce) a bridge.
enum class Status {
  ok,               // a profile was computed (it may still be non-physical: see BridgeState::physical)
  invalid_input,    // an input is outside its domain; `field` names it
  no_delta2_root,   // Eq. (6) has no root delta2 in (0, 90deg - theta] (cannot happen for valid input
                    // in exact arithmetic; reported instead of guessing)
  diverged,         // reference scheme: the profile left zeta > 0 / became non-finite
  step_limit,       // reference / arclength: iteration bound hit before the right contact line
  not_converged,    // fast: quadrature did not reach the tolerance within its interval budget
  no_bridge,        // branch queries: no (stable, physical) bridge exists for the request
};

const char* to_string(Status s) noexcept;
const char* to_string(Method m) noexcept;

// Input error, usable verbatim by an RPC layer: field name plus a readable message,
// e.g. {"theta_deg", "theta_deg must be in [0, 90), got 95"}.
struct InputError {
  std::string field;
  std::string message;
};

struct SolveOptions {
  Method method = Method::fast;
  // reference: step Delta z* (Eq. 3). The paper's default is 2e-6.
  double dz = 2e-6;
  // reference: the published implementation stops once zeta > 1.00001 sin(delta2).
  double stop_factor = 1.00001;
  // reference / arclength: hard bound on the number of steps (0 = automatic: 20 / dz for reference).
  long long max_steps = 0;
  // fast: requested relative accuracy of each quadrature (estimate |K21 - G10| per interval);
  // the delivered error is far smaller because the estimate is that of the lower-order rule.
  // arclength: relative tolerance of the RK7(8) controller.
  double rel_tol = 1e-10;
};

// One capillary bridge for given (r, theta, u*, delta1).
struct BridgeState {
  Status status = Status::invalid_input;
  std::string message;  // empty when status == ok; otherwise why (SSO: no allocation on success)
  std::string field;    // for invalid_input: the offending input field

  double r = 0, theta_rad = 0, ustar = 0;
  double delta1_rad = 0;  // half-filling angle on the small sphere (radius 1/r)
  double delta2_rad = 0;  // half-filling angle on the large sphere (radius 1)
  double dstar = 0;       // Eq. (7) inter-particle distance
  double vstar = 0;       // Eq. (8) liquid volume (solids excluded)
  double fstar = 0;       // Eq. (9) capillary force F / (2 pi gamma R2) = C of Eq. (6)
  double sstar = 0;       // meniscus (liquid-gas) area, Eq. (24) / R2^2
  double pi_rr = 0;       // Eq. (21) orientation tensor rho-rho (= phi-phi) component
  double pi_zz = 0;       // Eq. (21) orientation tensor z-z component
  double estar = 0;       // Eq. (12) free energy
  double neck_radius = 0;       // min zeta along the profile
  double contact_radius1 = 0;   // sin(delta1) / r
  double contact_radius2 = 0;   // sin(delta2)
  double cap_area1 = 0;         // wetted area on the small sphere 2 pi (1 - cos delta1) / r^2
  double cap_area2 = 0;         // wetted area on the large sphere 2 pi (1 - cos delta2)
  double zf = 0;                // axial length of the meniscus between the contact lines
  // V* > 0 and d* >= -tol, tol = 64 eps (zf + (1 - cos delta1)/r + 1 - cos delta2): d* is a
  // difference of those terms (Eq. 7), so a bridge solved for d* = 0 (contact) comes back within a
  // few ulps of them on either side; the tolerance keeps it physical (detail.h: dstar_tolerance).
  bool physical = false;
  long long work = 0;           // integrand evaluations (fast) / steps (reference, arclength)

  bool ok() const noexcept { return status == Status::ok; }
  double delta1_deg() const noexcept;
  double delta2_deg() const noexcept;
};

}  // namespace pendular::bridge
