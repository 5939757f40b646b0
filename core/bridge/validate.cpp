#include "bridge/validate.h"

#include <cmath>
#include <cstdio>

namespace pendular::bridge {
namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

InputError err(const char* field, const std::string& range, double got) {
  return InputError{field, std::string(field) + " must be in " + range + ", got " + num(got)};
}

}  // namespace

std::optional<InputError> validate_r(double r) {
  if (!std::isfinite(r) || r < 1.0 || r > 1e3) return err("r", "[1, 1000]", r);
  return std::nullopt;
}

std::optional<InputError> validate_theta_deg(double theta_deg) {
  if (!std::isfinite(theta_deg) || theta_deg < 0.0 || theta_deg >= 90.0)
    return err("theta_deg", "[0, 90)", theta_deg);
  return std::nullopt;
}

std::optional<InputError> validate_ustar(double ustar) {
  if (!std::isfinite(ustar) || ustar < 0.0 || ustar > 1e6) return err("ustar", "[0, 1e6]", ustar);
  return std::nullopt;
}

std::optional<InputError> validate_delta1_deg(double delta1_deg, double theta_deg) {
  const double hi = 90.0 - theta_deg;
  if (!std::isfinite(delta1_deg) || delta1_deg <= 0.0 || delta1_deg > hi)
    return err("delta1_deg", "(0, 90 - theta_deg] = (0, " + num(hi) + "]", delta1_deg);
  return std::nullopt;
}

std::optional<InputError> validate_dstar(double dstar) {
  if (!std::isfinite(dstar) || dstar < 0.0 || dstar > 1e3) return err("dstar", "[0, 1000]", dstar);
  return std::nullopt;
}

std::optional<InputError> validate_vstar(double vstar) {
  if (!std::isfinite(vstar) || vstar <= 0.0 || vstar > 1e3) return err("vstar", "(0, 1000]", vstar);
  return std::nullopt;
}

std::optional<InputError> validate_n(long long n) {
  if (n < 2 || n > 100000) return err("n", "[2, 100000]", static_cast<double>(n));
  return std::nullopt;
}

std::optional<InputError> validate_options(const SolveOptions& o) {
  if (o.method != Method::fast && o.method != Method::reference && o.method != Method::arclength)
    return InputError{"method", "method must be one of fast, reference, arclength"};
  if (!std::isfinite(o.dz) || o.dz < 1e-8 || o.dz > 1e-1) return err("dz", "[1e-8, 0.1]", o.dz);
  if (!std::isfinite(o.stop_factor) || o.stop_factor < 1.0 || o.stop_factor > 1.1)
    return err("stop_factor", "[1, 1.1]", o.stop_factor);
  if (!std::isfinite(o.rel_tol) || o.rel_tol < 1e-18 || o.rel_tol > 1e-3)
    return err("rel_tol", "[1e-18, 1e-3]", o.rel_tol);
  if (o.max_steps < 0) return err("max_steps", "[0, inf)", static_cast<double>(o.max_steps));
  return std::nullopt;
}

std::optional<InputError> validate_branch_inputs(double r, double theta_deg, double ustar,
                                                 const SolveOptions& opts) {
  if (auto e = validate_r(r)) return e;
  if (auto e = validate_theta_deg(theta_deg)) return e;
  if (auto e = validate_ustar(ustar)) return e;
  return validate_options(opts);
}

std::optional<InputError> validate_solve_inputs(double r, double theta_deg, double ustar,
                                                double delta1_deg, const SolveOptions& opts) {
  if (auto e = validate_r(r)) return e;
  if (auto e = validate_theta_deg(theta_deg)) return e;
  if (auto e = validate_ustar(ustar)) return e;
  if (auto e = validate_delta1_deg(delta1_deg, theta_deg)) return e;
  return validate_options(opts);
}

}  // namespace pendular::bridge
