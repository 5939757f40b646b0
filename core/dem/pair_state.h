// Per-pair persistent state, carried across neighbour-list rebuilds keyed by the pair's particle
// ids and periodic image shift. Dry law: the tangential spring. The wet law's meniscus
// (capillary::Meniscus) lives in a parallel array, PairList::meniscus, allocated only in wet scenes:
// the dry kernel streams 24 bytes per pair, as before.
#pragma once

#include "dem/vec3.h"
#include "capillary/meniscus.h"

namespace pendular::dem {

struct PairState {
  V3 shear_force_n{0.0, 0.0, 0.0};  // tangential force on the pair's first particle, N
  bool empty() const { return shear_force_n.x == 0.0 && shear_force_n.y == 0.0 && shear_force_n.z == 0.0; }
};

// The rolling spring of a pair (dem/law/rolling.h), in a parallel array (PairList::rolling) kept
// only by scenes with a rolling model: the dry kernel of the others streams 24 bytes per pair.
// Unlike the shear force it does not change sign when a rebuild swaps the pair's spheres (the
// rolling velocity R* (w1 - w2) x n keeps its sign).
struct RollingState {
  V3 spring_n{0.0, 0.0, 0.0};  // N: the rolling moment on sphere 1 is -R* n x (spring + dashpot)
  bool empty() const { return spring_n.x == 0.0 && spring_n.y == 0.0 && spring_n.z == 0.0; }
};

// What a rebuild must carry for one pair: a spring or a present meniscus (a stretched meniscus has
// no spring; dropping it would rupture it silently).
// Wet kernel cache of one pair, parallel to PairList::meniscus, reset at every rebuild (and so on
// set_capillary). Both values depend only on the pair's (r, u*), which a scene keeps between
// rebuilds (radii are changed only with a rebuild). They spare the bridge-table lookup when its
// result is already known, bit for bit: capillary::capillary_pair is still the law.
struct BridgeCache {
  // >= 0: the pair's Meniscus holds the bridge at contact (d* = 0) and this is its force, N
  // (2 pi gamma R2 F*(r, u*, 0) from the lookup that set it); -1: it does not (absent, stretched).
  double contact_force_n = -1.0;
  // d*_rupt(r, u*) as BridgeTable::rupture_distance returns it (bit-identical to the lookup's
  // rupture test); -1 not yet asked; 0 not covered (the lookup then reports the error).
  double rupture_dstar = -1.0;
};

inline bool carries_state(const PairState& s, const capillary::Meniscus* m, const RollingState* r = nullptr) {
  return !s.empty() || (m && m->present) || (r && !r->empty());
}

}  // namespace pendular::dem
