// Scene-wide inputs of the capillary law: suction, surface tension, contact angle, meniscus mode
// and the scene's bridge table (SI at this boundary).
#pragma once

#include <memory>
#include <optional>

#include "bridge/state.h"
#include "tables/bridge_table.h"
#include "capillary/meniscus_mode.h"

namespace pendular::capillary {

using InputError = bridge::InputError;

struct CapillaryParams {
  double suction_pa = 0;         // u_c = u_g - u_l > 0 (constant over the scene: suction-controlled)
  double gamma_n_per_m = 0.073;  // liquid-gas surface tension
  double theta_deg = 0;          // contact angle (must be the table's)
  MeniscusMode mode = kDefaultMeniscusMode;
  // The scene's table, shared with whoever built it (a daemon's cache, a protocol); unused if dry.
  std::shared_ptr<const tables::BridgeTable> table;
};

// Domain check, first failing field returned ({"table", ...}, {"suction_pa", ...}, ...):
//  * dry: nothing else is read (may have no table).
//  * otherwise: table non-null and non-empty; suction_pa > 0 and gamma_n_per_m > 0, finite;
//    theta_deg equal to the table's (1e-9 deg), because the table was solved for one angle;
//    for a scene table also gamma and suction among the table's (1e-12 relative): a different
//    value would map pairs onto u* the table does cover, but for the wrong physics. A blanket
//    table is dimensionless in u*, so any suction / gamma whose u* it covers is accepted (pairs
//    outside then fail per pair, see capillary_pair.h).
std::optional<InputError> validate(const CapillaryParams& p);

}  // namespace pendular::capillary
