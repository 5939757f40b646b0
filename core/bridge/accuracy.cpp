#include "bridge/accuracy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace pendular::bridge {
namespace {

constexpr std::array<Output, 14> kAll = {
    Output::zf,          Output::dstar,     Output::vstar,     Output::fstar,           Output::sstar,
    Output::pi_rr,       Output::pi_zz,     Output::delta2,    Output::neck_radius,     Output::estar,
    Output::cap_area1,   Output::cap_area2, Output::contact_radius1, Output::contact_radius2,
};

// Volume of the cap of a sphere of radius rho cut at half-angle delta: pi rho^3 (2 - 3 cos + cos^3) / 3,
// with 1 - cos = 2 sin^2(delta/2) so that small caps do not cancel.
double cap_volume(double rho, double delta) {
  const double h = 2.0 * std::sin(0.5 * delta) * std::sin(0.5 * delta);  // 1 - cos(delta)
  return std::numbers::pi * rho * rho * rho * h * h * (3.0 - h) / 3.0;
}

// kappa = C / (delta2 |G'(delta2)|), the condition number of the delta2 root of Eq. (6).
double delta2_condition(const BridgeState& s) {
  const double d2 = s.delta2_rad;
  if (!(d2 > 0)) return 0.0;
  const double gp = std::abs(std::sin(2.0 * d2 + s.theta_rad) + 0.5 * s.ustar * std::sin(2.0 * d2));
  const double tiny = std::numeric_limits<double>::min();
  return std::min(1e300, std::abs(s.fstar) / std::max(d2 * gp, tiny));
}

// d output / d delta2 through the large sphere's cap (zero for outputs that do not depend on it).
double delta2_sensitivity(const BridgeState& s, Output o) {
  const double d2 = s.delta2_rad, sn = std::sin(d2);
  switch (o) {
    case Output::dstar: return sn;                                      // - (1 - cos delta2)
    case Output::vstar: return std::numbers::pi * sn * sn * sn;         // - cap volume
    case Output::estar: return 2.0 * std::numbers::pi * std::cos(s.theta_rad) * sn;
    case Output::cap_area2: return 2.0 * std::numbers::pi * sn;
    case Output::contact_radius2: return std::abs(std::cos(d2));
    default: return 0.0;
  }
}

}  // namespace

std::span<const Output> all_outputs() noexcept { return kAll; }

const char* to_string(Output o) noexcept {
  switch (o) {
    case Output::zf: return "zf";
    case Output::dstar: return "dstar";
    case Output::vstar: return "vstar";
    case Output::fstar: return "fstar";
    case Output::sstar: return "sstar";
    case Output::pi_rr: return "pi_rr";
    case Output::pi_zz: return "pi_zz";
    case Output::delta2: return "delta2";
    case Output::neck_radius: return "neck_radius";
    case Output::estar: return "estar";
    case Output::cap_area1: return "cap_area1";
    case Output::cap_area2: return "cap_area2";
    case Output::contact_radius1: return "contact_radius1";
    case Output::contact_radius2: return "contact_radius2";
  }
  return "?";
}

double value(const BridgeState& s, Output o) noexcept {
  switch (o) {
    case Output::zf: return s.zf;
    case Output::dstar: return s.dstar;
    case Output::vstar: return s.vstar;
    case Output::fstar: return s.fstar;
    case Output::sstar: return s.sstar;
    case Output::pi_rr: return s.pi_rr;
    case Output::pi_zz: return s.pi_zz;
    case Output::delta2: return s.delta2_rad;
    case Output::neck_radius: return s.neck_radius;
    case Output::estar: return s.estar;
    case Output::cap_area1: return s.cap_area1;
    case Output::cap_area2: return s.cap_area2;
    case Output::contact_radius1: return s.contact_radius1;
    case Output::contact_radius2: return s.contact_radius2;
  }
  return 0.0;
}

double scale(const BridgeState& s, Output o) noexcept {
  const double length = std::max(s.zf, s.neck_radius);
  // A band of the neck's radius and of that length: S* when the meniscus is short (r = 1 with
  // delta1 -> 90 - theta, where S* -> 0 with zf).
  const double area = std::max(s.sstar, 2.0 * std::numbers::pi * s.neck_radius * length);
  switch (o) {
    case Output::zf:
    case Output::dstar: return length;
    case Output::vstar: return std::abs(s.vstar) + cap_volume(1.0 / s.r, s.delta1_rad) + cap_volume(1.0, s.delta2_rad);
    case Output::sstar:
    case Output::pi_rr:
    case Output::pi_zz: return area;
    case Output::estar: return area + std::abs(s.ustar * s.vstar) + std::cos(s.theta_rad) * (s.cap_area1 + s.cap_area2);
    default: return std::abs(value(s, o));
  }
}

bool in_core_domain(double r, double ustar) noexcept { return r <= 20.0 && ustar <= 2e4; }

double contract_eps(const BridgeState& s, const SolveOptions& options) noexcept {
  switch (options.method) {
    case Method::fast: {
      const double base = in_core_domain(s.r, s.ustar) ? 1e-12 : 1e-11;
      return base * std::max(1.0, options.rel_tol / 1e-10);
    }
    case Method::arclength: {
      const double start = std::sin(std::min(s.delta1_rad + s.theta_rad, std::numbers::pi / 2));
      return std::max(1000.0 * options.rel_tol, 1e-13) + 1e-14 / std::max(start, 1e-300);
    }
    case Method::reference: return std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

double error_bound(const BridgeState& s, const SolveOptions& options, Output o) noexcept {
  const double eps = contract_eps(s, options);
  if (!std::isfinite(eps)) return eps;
  const double kappa = delta2_condition(s);
  double delta2_err = eps * (1.0 + kappa) * s.delta2_rad;
  if (options.method == Method::arclength) delta2_err += 1e-16;
  if (o == Output::delta2) return delta2_err;
  return eps * scale(s, o) + delta2_sensitivity(s, o) * delta2_err;
}

}  // namespace pendular::bridge
