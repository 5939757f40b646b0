#include "tables/derived.h"

#include <cmath>
#include <numbers>

namespace pendular::tables {

namespace {
// 1 - cos d without cancellation.
double one_minus_cos(double d) noexcept {
  const double s = std::sin(0.5 * d);
  return 2 * s * s;
}
}  // namespace

double free_energy_star(double r, double theta_rad, double ustar, const BridgeValues& v) noexcept {
  return ustar * v.vstar + v.sstar -
         2 * std::numbers::pi * std::cos(theta_rad) *
             (one_minus_cos(v.delta1_rad) / (r * r) + one_minus_cos(v.delta2_rad));
}

double neck_radius_star(double ustar, double fstar) noexcept {
  return 2 * fstar / (1 + std::sqrt(1 + 2 * ustar * fstar));
}

}  // namespace pendular::tables
