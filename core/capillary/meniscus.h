// The per-pair meniscus state, as a plain aggregate with no dependencies, so that dem::PairState
// can hold it (carried across neighbour rebuilds) without pulling in the capillary law.
#pragma once

namespace pendular::capillary {

// Per-pair persistent state (lives in dem::PairState, carried across neighbour rebuilds): whether
// the pair holds a meniscus (the history contacts_then_stretched needs) and its F* at the last
// call. Nothing else: the step needs only the force, so it asks the table for F* alone
// (BridgeTable::lookup_force, a sixth of the full interpolation), and the record steps that need
// the volume and the filling angles look them up at the geometry they measure
// (wet::measure_wet). Float: a diagnostic good to the table's ~1e-4; the state is streamed every step.
struct Meniscus {
  bool present = false;
  float fstar = 0;  // F / (2 pi gamma R2) at the last call
};

}  // namespace pendular::capillary
