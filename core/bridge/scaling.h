// The paper's scaling (Section 2) between the dimensionless bridge and SI: lengths by R2 (the
// larger radius), pressure by gamma / R2, force by 2 pi gamma R2. One place, so that no caller
// writes its own 2 pi.
#pragma once

#include <numbers>

namespace pendular::bridge {

inline double force_n(double fstar, double r2_m, double gamma_n_per_m) noexcept {
  return 2 * std::numbers::pi * gamma_n_per_m * r2_m * fstar;
}
inline double volume_m3(double vstar, double r2_m) noexcept { return vstar * r2_m * r2_m * r2_m; }
inline double length_m(double length_star, double r2_m) noexcept { return length_star * r2_m; }
inline double ustar_of(double suction_pa, double r2_m, double gamma_n_per_m) noexcept {
  return suction_pa * r2_m / gamma_n_per_m;
}

}  // namespace pendular::bridge
