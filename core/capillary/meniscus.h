// The per-pair meniscus state, as a plain aggregate with no dependencies, so that dem::PairState
// can hold it (carried across neighbour rebuilds) without pulling in the capillary law.
#pragma once

namespace pendular::capillary {

// Per-pair persistent state (lives in dem::PairState, carried across neighbour rebuilds).
// Floats: the values are diagnostics / record-step inputs good to the table's ~1e-4, and the
// pair state is streamed every step. Angles: delta1 on the SMALLER sphere, delta2 on the larger
// (equal radii: delta1 is on the pair's first particle).
struct Meniscus {
  bool present = false;
  float vstar = 0, fstar = 0;            // V_l / R2^3, F / (2 pi gamma R2) at the last call
  float delta1_rad = 0, delta2_rad = 0;  // filling angles at the last call
};

}  // namespace pendular::capillary
