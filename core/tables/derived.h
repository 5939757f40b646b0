// Quantities derived from a table's interpolated values (BridgeValues), in the forms that keep
// their accuracy where the direct ones cancel. Dimensionless, as the table's values.
//
// A table stores F*, V*, S*, delta1, delta2 and pi (Eqs. 6-11, 21); the free energy and the neck
// radius that a bridge query also reports follow from them exactly, so they are not tabulated.
#pragma once

#include "tables/bridge_table.h"

namespace pendular::tables {

// Eq. (12): E* = u* V* + S* - 2 pi cos(theta) [(1 - cos delta1) / r^2 + 1 - cos delta2], with
// 1 - cos d written 2 sin^2(d / 2), which has no cancellation at small filling angles (at
// delta = 1e-5 rad, 1 - cos d = 5e-11 keeps only about 6 correct digits).
// Domain: r >= 1, theta_rad in [0, pi/2), ustar >= 0, v.exists. Error: the table's error of its
// inputs (v.error_bound relative on V*), plus a few ulps of the largest term.
double free_energy_star(double r, double theta_rad, double ustar, const BridgeValues& v) noexcept;

// Eq. (6) at a neck (zeta' = 0): zeta_n + u* zeta_n^2 / 2 = F*, solved in the root form
// 2 F* / (1 + sqrt(1 + 2 u* F*)), which is F* at u* = 0 and cancels nowhere. Exact when the
// profile has an interior neck; otherwise (the profile's minimum is at a contact line) a lower
// bound on its smallest radius. Domain: ustar >= 0, fstar >= 0. Error: a few ulps relative, plus
// the table's relative error of F*.
double neck_radius_star(double ustar, double fstar) noexcept;

}  // namespace pendular::tables
