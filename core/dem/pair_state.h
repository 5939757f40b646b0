// Per-pair persistent state, carried across neighbour-list rebuilds keyed by the pair's particle
// ids and periodic image shift. Dry law: the tangential spring. A wet law adds its meniscus here.
#pragma once

#include "dem/vec3.h"

namespace pendular::dem {

struct PairState {
  V3 shear_force_n{0.0, 0.0, 0.0};  // tangential force on the pair's first particle, N
  bool empty() const { return shear_force_n.x == 0.0 && shear_force_n.y == 0.0 && shear_force_n.z == 0.0; }
};

}  // namespace pendular::dem
