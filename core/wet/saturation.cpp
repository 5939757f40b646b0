#include "wet/saturation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pendular::wet {

double saturation(double total_liquid_volume_m3, double cell_volume_m3, double solid_volume_m3) {
  if (!(std::isfinite(total_liquid_volume_m3) && total_liquid_volume_m3 >= 0))
    throw std::invalid_argument("saturation: total_liquid_volume_m3 must be finite and >= 0, got " +
                                std::to_string(total_liquid_volume_m3));
  if (!(std::isfinite(solid_volume_m3) && solid_volume_m3 >= 0))
    throw std::invalid_argument("saturation: solid_volume_m3 must be finite and >= 0, got " +
                                std::to_string(solid_volume_m3));
  if (!(std::isfinite(cell_volume_m3) && cell_volume_m3 > solid_volume_m3))
    throw std::invalid_argument("saturation: cell_volume_m3 must be finite and > solid_volume_m3 (" +
                                std::to_string(solid_volume_m3) + "), got " +
                                std::to_string(cell_volume_m3));
  return total_liquid_volume_m3 / (cell_volume_m3 - solid_volume_m3);
}

}  // namespace pendular::wet
