// What a bridge table covers: the scene's contact angle, particle radii and suction(s) (SI at this
// boundary), the accuracy target, and the versions that make up its identity (cache key).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridge/state.h"

namespace pendular::tables {

// Field-naming input error, shared with the bridge API: {"rmax_m", "rmax_m must be ..."}.
using InputError = bridge::InputError;

// Binary layout version of BridgeTable::serialize(); bumped on any layout or meaning change.
// 2: scene tables interpolate d*_rupt^(-1/4) instead of log d*_rupt (same layout, but the same
// node data means another interpolant, and the refinement picks other grids).
// 3: branches continued past delta1 = 90 deg - theta with the admissibility mask (nodes there
// were build errors before), node values stored as the interpolated quantities (F*, V* in scene
// tables, no longer their logarithms), admissibility statistics in the header; blanket tables
// refined to their target.
inline constexpr std::uint32_t kTableFormatVersion = 3;
// Version of the bridge solver the nodes were computed with (owned by core/bridge).
inline constexpr const char* kBridgeSolverVersion = bridge::kSolverVersion;

struct TableSpec {
  double theta_deg = 0;              // contact angle, [0, 85]
  double rmin_m = 0, rmax_m = 0;     // particle radius range, 0 < rmin_m <= rmax_m, rmax/rmin <= 20
  std::vector<double> suctions_pa;   // u_c values (one, or a suction path); each > 0
  double gamma_n_per_m = 0.073;      // surface tension, (0, 1]
  double rel_accuracy = 1e-4;        // target max relative error of F* and V*, [1e-6, 1e-1]
  // Scene mode (false): (r, u*) covers exactly what pairs of radii in [rmin, rmax] reach at the
  // given suctions: u* = u_c R2 / gamma in [u_c rmin/gamma, u_c rmax/gamma], 1 <= r <= R2/rmin.
  // Blanket mode (true): the paper's data set layout (Section 3.1): 8 r values uniform in
  // [1, rmax/rmin], u* uniform in [0, u*max] in 350 intervals, u*max where the mean filling angle
  // (delta1 + delta2)/2 of the contact bridge drops below 1 degree. suctions_pa and gamma are not
  // used (may be empty); rel_accuracy only sets the resolution along the branch.
  bool blanket = false;
};

// Domain check of every field (in the order listed above); the first failing field is returned.
// Also rejects scenes whose u* exceeds 2e4 (outside the solver's tested range).
std::optional<InputError> validate(const TableSpec& spec);

// Content hash (16 hex digits, FNV-1a 64) of the canonicalised spec (suctions sorted and
// de-duplicated, numbers printed with 17 significant digits) plus kBridgeSolverVersion and
// kTableFormatVersion. Stable across runs and machines; any field change changes it.
// Domain: any spec (invalid specs hash too; validate first).
std::string spec_key(const TableSpec& spec);

// The canonical text spec_key hashes (for logs and debugging).
std::string canonical_spec(const TableSpec& spec);

}  // namespace pendular::tables
