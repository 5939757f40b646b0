// Configurations for given (r, theta, u*): the curve over delta1 in (0, 90deg - theta],
// its stable/unstable branches, rupture, the stable bridge at a distance, contact (paper Section 2.2).
//
// Stability (Section 2.2, Eq. 12): for a d* below rupture there are two bridges; the one with the
// larger volume (larger delta1, the "upper" branch) has the lower free energy E* and is stable.
// Along delta1, d*(delta1) rises to its maximum d*_rupt at delta1_rupt, then falls: delta1 >
// delta1_rupt is the stable branch, delta1 < delta1_rupt the unstable one.
#pragma once

#include <optional>
#include <vector>

#include "bridge/state.h"

namespace pendular::bridge {

struct RuptureResult {
  Status status = Status::invalid_input;
  std::string field, message;
  double dstar_rupture = 0;      // largest d* that has a physical solution
  double delta1_rupture_rad = 0; // where d*(delta1) peaks; ~1e-8 relative (golden section on a
                                 // quadratic maximum); d*_rupt itself to ~1e-15 relative
  BridgeState bridge;            // the bridge at rupture
};
// Domain: r in [1, 1e3], theta_deg in [0, 90), ustar in [0, 1e6]. Cost ~150 solves.
RuptureResult rupture(double r, double theta_deg, double ustar, const SolveOptions& opts = {});

struct AtDistanceResult {
  Status status = Status::invalid_input;  // ok, invalid_input or no_bridge
  std::string field, message;  // e.g. "no bridge: beyond rupture at d*_rupt = 0.1234"
  double dstar_rupture = 0;
  BridgeState bridge;  // the stable bridge with bridge.dstar == dstar (to ~1e-14 absolute)
};
// Stable bridge at distance dstar >= 0. Domain: as rupture() plus dstar in [0, 1e3].
AtDistanceResult at_distance(double r, double theta_deg, double ustar, double dstar,
                             const SolveOptions& opts = {});
// The stable bridge at contact, d* = 0.
AtDistanceResult contact(double r, double theta_deg, double ustar, const SolveOptions& opts = {});

enum class Stability { stable, unstable, non_physical, no_solution };
const char* to_string(Stability s) noexcept;

struct SweepPoint {
  Stability label = Stability::no_solution;
  BridgeState bridge;
};
struct SweepResult {
  Status status = Status::invalid_input;
  std::string field, message;
  double dstar_rupture = 0, delta1_rupture_rad = 0;  // 0 if no physical bridge exists
  std::vector<SweepPoint> points;  // n points, delta1 equally spaced in (0, 90 - theta]
};
// Domain: as rupture() plus n in [2, 100000].
SweepResult sweep(double r, double theta_deg, double ustar, int n, const SolveOptions& opts = {});

}  // namespace pendular::bridge
