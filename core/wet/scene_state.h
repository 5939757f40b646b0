// The wet state of a scene at a record step: menisci, degree of saturation, the pendular-regime
// validity diagnostic and the capillary stresses (Eq. 17 and force-based), from the menisci the
// DEM step carries. Computed on demand, never per step.
#pragma once

#include <cstddef>

#include "dem/scene.h"
#include "wet/wet_stress.h"

namespace pendular::wet {

struct WetSceneState {
  std::size_t menisci = 0;
  double saturation = 0;                    // S_r = sum V_l / V_voids, fraction
  double overlapping_menisci_fraction = 0;  // particles carrying two overlapping wetted caps
  CapillaryStressReport stress;             // Eq. 17 beside Love–Weber over capillary forces
};

// Domain: a wet scene (settings().capillary set, mode not dry). Throws std::invalid_argument for a
// dry scene, std::runtime_error naming the pair if a meniscus lies outside the table. Cost: one
// table lookup per meniscus plus the cap-overlap test, O(menisci).
WetSceneState measure_wet(const dem::Scene& scene);

}  // namespace pendular::wet
