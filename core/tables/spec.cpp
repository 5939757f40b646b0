#include "tables/spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tables/fnv.h"

namespace pendular::tables {
namespace {

std::string num(double x) {
  if (x == 0) x = 0;  // -0 and +0 are the same spec
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string show(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

InputError err(const char* field, const std::string& what) {
  return InputError{field, std::string(field) + " " + what};
}

}  // namespace

std::optional<InputError> validate(const TableSpec& s) {
  if (!std::isfinite(s.theta_deg) || s.theta_deg < 0 || s.theta_deg > 85)
    return err("theta_deg", "must be in [0, 85], got " + show(s.theta_deg));
  if (!std::isfinite(s.rmin_m) || s.rmin_m <= 0 || s.rmin_m > 1)
    return err("rmin_m", "must be in (0, 1] m, got " + show(s.rmin_m));
  if (!std::isfinite(s.rmax_m) || s.rmax_m < s.rmin_m || s.rmax_m > 1)
    return err("rmax_m", "must be in [rmin_m, 1] m = [" + show(s.rmin_m) + ", 1], got " +
                             show(s.rmax_m));
  if (s.rmax_m > 20 * s.rmin_m * (1 + 1e-12))  // 1e-12: a ratio of 20 written in decimal
    return err("rmax_m", "must be <= 20 rmin_m (radius ratio tested up to 20), got rmax/rmin = " +
                             show(s.rmax_m / s.rmin_m));
  const bool gamma_ok = std::isfinite(s.gamma_n_per_m) && s.gamma_n_per_m > 0 && s.gamma_n_per_m <= 1;
  if (!s.blanket) {
    if (s.suctions_pa.empty()) return err("suctions_pa", "must hold at least one suction");
    if (s.suctions_pa.size() > 64)
      return err("suctions_pa", "must hold at most 64 suctions, got " +
                                    std::to_string(s.suctions_pa.size()));
    for (double u : s.suctions_pa)
      if (!std::isfinite(u) || u <= 0 || u > 1e9)
        return err("suctions_pa", "entries must be in (0, 1e9] Pa, got " + show(u));
    if (gamma_ok)
      for (double u : s.suctions_pa)
        if (u * s.rmax_m / s.gamma_n_per_m > 2e4)
          return err("suctions_pa", "u* = u_c rmax/gamma must be <= 2e4, got " +
                                        show(u * s.rmax_m / s.gamma_n_per_m) + " for u_c = " +
                                        show(u) + " Pa");
  }
  if (!gamma_ok)
    return err("gamma_n_per_m", "must be in (0, 1] N/m, got " + show(s.gamma_n_per_m));
  if (!std::isfinite(s.rel_accuracy) || s.rel_accuracy < 1e-6 || s.rel_accuracy > 0.1)
    return err("rel_accuracy", "must be in [1e-6, 0.1], got " + show(s.rel_accuracy));
  return std::nullopt;
}

std::string canonical_spec(const TableSpec& s) {
  std::vector<double> su = s.suctions_pa;
  std::sort(su.begin(), su.end());
  su.erase(std::unique(su.begin(), su.end()), su.end());
  std::string out = "pendular.tables;format=" + std::to_string(kTableFormatVersion) +
                    ";solver=" + kBridgeSolverVersion + ";theta_deg=" + num(s.theta_deg) +
                    ";rmin_m=" + num(s.rmin_m) + ";rmax_m=" + num(s.rmax_m) + ";suctions_pa=";
  for (std::size_t i = 0; i < su.size(); ++i) {
    if (i) out += ',';
    out += num(su[i]);
  }
  out += ";gamma_n_per_m=";
  out += num(s.gamma_n_per_m);
  out += ";rel_accuracy=";
  out += num(s.rel_accuracy);
  out += s.blanket ? ";blanket=1" : ";blanket=0";
  return out;
}

std::string spec_key(const TableSpec& s) {
  const std::string c = canonical_spec(s);
  const std::uint64_t h = detail::fnv1a64(c.data(), c.size());
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace pendular::tables
