// Per-pair persistent state, carried across neighbour-list rebuilds keyed by the pair's particle
// ids and periodic image shift. Dry law: the tangential spring. The wet law's meniscus
// (wet::Meniscus) lives in a parallel array, PairList::meniscus, allocated only in wet scenes:
// the dry kernel streams 24 bytes per pair, as before.
#pragma once

#include "dem/vec3.h"
#include "wet/meniscus.h"

namespace pendular::dem {

struct PairState {
  V3 shear_force_n{0.0, 0.0, 0.0};  // tangential force on the pair's first particle, N
  bool empty() const { return shear_force_n.x == 0.0 && shear_force_n.y == 0.0 && shear_force_n.z == 0.0; }
};

// What a rebuild must carry for one pair: a spring or a present meniscus (a stretched meniscus has
// no spring; dropping it would rupture it silently).
inline bool carries_state(const PairState& s, const wet::Meniscus* m) { return !s.empty() || (m && m->present); }

}  // namespace pendular::dem
