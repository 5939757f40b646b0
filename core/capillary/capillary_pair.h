// The per-pair capillary law the DEM force loop calls: meniscus life cycle per MeniscusMode and the
// attractive force 2 pi gamma R2 F* from the scene's bridge table. A plain inline function over
// scalars and one per-pair state (no allocation, no virtual call, no exception on the hot path).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "bridge/scaling.h"
#include "tables/bridge_table.h"
#include "capillary/capillary_params.h"
#include "capillary/meniscus.h"

namespace pendular::capillary {

enum class CapillaryStatus : std::uint8_t {
  none,           // no meniscus: zero force
  bridge,         // a meniscus: force_n > 0 set, state updated
  out_of_domain,  // the pair's (r, u*) is not covered by the table: an ERROR, not a zero force.
                  // The caller stops the step and reports pair_domain_error(params, r1, r2).
  // The pair asked for a bridge (a contact, or a pair apart the mode looks up) and the table has
  // none that is admissible there (delta1 would exceed 90 deg - theta, a concave bridge the
  // paper's model excludes: at small u* and large r the stable branch ends before contact).
  // Physics, not an error: no meniscus, zero force, state cleared. Counted at record steps
  // (WetSceneState::pairs_without_bridge), never silent.
  no_admissible_bridge,
};

enum class MeniscusEvent : std::uint8_t { none, formed, ruptured };

struct CapillaryResult {
  CapillaryStatus status = CapillaryStatus::none;
  MeniscusEvent event = MeniscusEvent::none;  // what this call changed in the state
  // Magnitude of the attraction, N (>= 0). Direction: along the branch vector, pulling the two
  // spheres together: force on 1 = +force_n l12/|l12|, on 2 the opposite (l12 from 1 to 2).
  double force_n = 0;
};

// Dimensionless pair variables (Section 2): R2 the larger radius, r = R2/R1 >= 1, u* = u_c R2/gamma,
// d* = max(d, 0) / R2 (an overlap takes the contact value: the paper neglects the DEM overlap in
// the bridge geometry, Section 3.1).
struct PairStar {
  double r2_m, r, ustar, dstar;
};
inline PairStar pair_star(const CapillaryParams& p, double r1_m, double r2_m, double gap_m) noexcept {
  const double big = std::max(r1_m, r2_m), small = std::min(r1_m, r2_m);
  return {big, big / small, bridge::ustar_of(p.suction_pa, big, p.gamma_n_per_m), std::max(gap_m, 0.0) / big};
}

// One pair, one step.
// Inputs: validated params (validate(p) == nullopt), radii r1_m, r2_m > 0, gap_m = |l12| - r1 - r2
// (< 0 on overlap), in_contact == (gap_m <= 0) as the contact law decides it, and the pair's state.
// Life cycle (state.present before -> after):
//   dry:                      always none; state cleared.
//   contacts_only:            present iff in_contact (looked up at d* = 0).
//   contacts_then_stretched:  forms when in_contact; while present, kept as long as the table has a
//                             stable bridge at d* (d* <= d*_rupt), else ruptured (event ruptured)
//                             and only a new contact re-forms it.
//   all_admissible:           present iff the table has a stable bridge at d*.
// A pair that touches gets its contact bridge if the table has an admissible one at (r, u*), else
// status no_admissible_bridge (and no meniscus, in every mode). Error: a lookup on a pair whose
// (r, u*) the table does not cover
// returns out_of_domain with the state untouched (force 0 must not be applied silently). A pair
// that needs no lookup (apart, no meniscus, history mode) is not checked: check_radii() at scene
// setup covers every pair at once. Accuracy: the table's (BridgeValues::error_bound on F*); the
// force is lookup_force's, equal to lookup()'s F* to rounding (~1e-15 relative).
inline CapillaryResult capillary_pair(const CapillaryParams& p, double r1_m, double r2_m, double gap_m,
                                      bool in_contact, Meniscus& state) noexcept {
  CapillaryResult res;
  bool want_lookup = false;
  switch (p.mode) {
    case MeniscusMode::dry:
      state = Meniscus{};
      return res;
    case MeniscusMode::contacts_only:
      want_lookup = in_contact;
      break;
    case MeniscusMode::contacts_then_stretched:
      want_lookup = in_contact || state.present;
      break;
    case MeniscusMode::all_admissible:
      want_lookup = true;
      break;
  }
  if (!want_lookup) {
    if (state.present) res.event = MeniscusEvent::ruptured;  // contacts_only: the contact opened
    state = Meniscus{};
    return res;
  }
  const PairStar s = pair_star(p, r1_m, r2_m, in_contact ? 0.0 : gap_m);
  const tables::BridgeTable::Force v = p.table->lookup_force(s.r, s.ustar, s.dstar);
  if (v.status == tables::LookupStatus::out_of_domain) {
    res.status = CapillaryStatus::out_of_domain;
    return res;
  }
  if (v.status == tables::LookupStatus::no_bridge || v.status == tables::LookupStatus::no_admissible_bridge) {
    if (state.present) res.event = MeniscusEvent::ruptured;
    state = Meniscus{};
    if (v.status == tables::LookupStatus::no_admissible_bridge) res.status = CapillaryStatus::no_admissible_bridge;
    return res;
  }
  if (!state.present) res.event = MeniscusEvent::formed;
  state.present = true;
  state.fstar = static_cast<float>(v.fstar);
  res.status = CapillaryStatus::bridge;
  res.force_n = bridge::force_n(v.fstar, s.r2_m, p.gamma_n_per_m);
  return res;
}

// The error text for an out_of_domain pair: names the pair (radii, optional particle ids), its
// (r, u*) and the table's covered range (tables::BridgeTable::domain_error). Empty if the pair is
// covered. Domain: p.table non-null. Not for the hot path (allocates).
std::string pair_domain_error(const CapillaryParams& p, double r1_m, double r2_m,
                              std::optional<std::uint32_t> id1 = std::nullopt,
                              std::optional<std::uint32_t> id2 = std::nullopt);

// Scene-setup check that every pair of the given radii is covered: for a scene or blanket table
// the covered set in (R1, R2) is a box, so the extreme pairs (min, min), (min, max), (max, max)
// decide. Returns the first failing pair's pair_domain_error, or nullopt. Domain: validated params
// with a table (dry: always nullopt); radii > 0. Empty span: nullopt.
std::optional<std::string> check_radii(const CapillaryParams& p, std::span<const double> radii_m);

}  // namespace pendular::capillary
