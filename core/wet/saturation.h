// Degree of saturation of a periodic cell: S_r = sum V_l / V_voids (record steps).
#pragma once

namespace pendular::wet {

// S_r = total_liquid_volume_m3 / (cell_volume_m3 - solid_volume_m3), dimensionless.
// Domain: all finite; total_liquid_volume_m3 >= 0, solid_volume_m3 >= 0,
// cell_volume_m3 > solid_volume_m3. Throws std::invalid_argument naming the argument otherwise.
// The solid volume must be that of the spheres in the cell (overlaps not subtracted, as in the
// paper's porosity). Error: rounding only.
double saturation(double total_liquid_volume_m3, double cell_volume_m3, double solid_volume_m3);

}  // namespace pendular::wet
