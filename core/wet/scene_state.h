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
  // Pairs that ask the capillary law for a bridge and get none because none is admissible there
  // (CapillaryStatus::no_admissible_bridge: the stable bridge would have delta1 > 90 deg - theta,
  // at small u* and large radius ratio): the contacts (any wet mode) and, in all_admissible, the
  // pairs apart within the table's rupture distance. They hold no meniscus.
  std::size_t pairs_without_bridge = 0;
  double saturation = 0;                    // S_r = sum V_l / V_voids, fraction
  double overlapping_menisci_fraction = 0;  // particles carrying two overlapping wetted caps
  CapillaryStressReport stress;             // Eq. 17 beside Love–Weber over capillary forces
};

// Domain: a wet scene (settings().capillary set, mode not dry). Throws std::invalid_argument for a
// dry scene, std::runtime_error naming the pair if a meniscus lies outside the table. Cost: one
// table lookup per meniscus and per listed pair without one that the law would look up (a
// contact; in all_admissible any pair), plus the cap-overlap test.
WetSceneState measure_wet(const dem::Scene& scene);

}  // namespace pendular::wet
