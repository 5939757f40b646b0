#include "capillary/capillary_pair.h"

#include <sstream>

namespace pendular::capillary {

std::string pair_domain_error(const CapillaryParams& p, double r1_m, double r2_m,
                              std::optional<std::uint32_t> id1, std::optional<std::uint32_t> id2) {
  if (p.table == nullptr) return "capillary pair: no bridge table";
  const PairStar s = pair_star(p, r1_m, r2_m, 0.0);
  const std::optional<std::string> why = p.table->domain_error(s.r, s.ustar);
  if (!why) return {};
  std::ostringstream o;
  o.precision(10);
  o << "capillary pair";
  if (id1 && id2) o << " (particles " << *id1 << ", " << *id2 << ")";
  o << " with radii R1 = " << r1_m << " m, R2 = " << r2_m << " m (r = " << s.r << ", u* = " << s.ustar
    << " at u_c = " << p.suction_pa << " Pa, gamma = " << p.gamma_n_per_m
    << " N/m) is outside the bridge table: " << *why << "; the table covers r in [1, "
    << p.table->r_max() << "], u* in [" << p.table->ustar_min() << ", " << p.table->ustar_max()
    << "] (radii " << p.table->spec().rmin_m << " .. " << p.table->spec().rmax_m << " m)";
  return o.str();
}

std::optional<std::string> check_radii(const CapillaryParams& p, std::span<const double> radii_m) {
  if (p.mode == MeniscusMode::dry || radii_m.empty()) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(radii_m.begin(), radii_m.end());
  const double pairs[3][2] = {{*lo, *lo}, {*lo, *hi}, {*hi, *hi}};
  for (const auto& pr : pairs) {
    std::string e = pair_domain_error(p, pr[0], pr[1]);
    if (!e.empty()) return e;
  }
  return std::nullopt;
}

}  // namespace pendular::capillary
