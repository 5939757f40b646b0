#include "capillary/capillary_params.h"

#include <cmath>
#include <sstream>

namespace pendular::capillary {
namespace {
std::string num(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}
bool close_rel(double a, double b, double tol) { return std::abs(a - b) <= tol * std::abs(b); }
}  // namespace

std::optional<InputError> validate(const CapillaryParams& p) {
  if (p.mode == MeniscusMode::dry) return std::nullopt;
  if (p.table == nullptr || p.table->empty())
    return InputError{"table", std::string("meniscus mode ") + to_string(p.mode) +
                                   " needs a built bridge table, got none"};
  if (!(std::isfinite(p.suction_pa) && p.suction_pa > 0))
    return InputError{"suction_pa", "suction_pa must be finite and > 0, got " + num(p.suction_pa)};
  if (!(std::isfinite(p.gamma_n_per_m) && p.gamma_n_per_m > 0))
    return InputError{"gamma_n_per_m", "gamma_n_per_m must be finite and > 0, got " + num(p.gamma_n_per_m)};
  const tables::TableSpec& spec = p.table->spec();
  if (!(std::abs(p.theta_deg - spec.theta_deg) <= 1e-9))
    return InputError{"theta_deg", "theta_deg " + num(p.theta_deg) + " differs from the bridge table's " +
                                       num(spec.theta_deg)};
  if (!spec.blanket) {
    if (!close_rel(p.gamma_n_per_m, spec.gamma_n_per_m, 1e-12))
      return InputError{"gamma_n_per_m", "gamma_n_per_m " + num(p.gamma_n_per_m) +
                                             " differs from the bridge table's " + num(spec.gamma_n_per_m)};
    bool found = false;
    std::string list;
    for (double s : spec.suctions_pa) {
      found = found || close_rel(p.suction_pa, s, 1e-12);
      list += (list.empty() ? "" : ", ") + num(s);
    }
    if (!found)
      return InputError{"suction_pa", "suction_pa " + num(p.suction_pa) +
                                          " is not among the bridge table's suctions [" + list + "] Pa"};
  }
  return std::nullopt;
}

}  // namespace pendular::capillary
