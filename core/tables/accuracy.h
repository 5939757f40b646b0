// Accuracy of a table against direct solves (bridge::rupture + bridge::at_distance).
#pragma once

#include <cstdint>

#include "tables/bridge_table.h"

namespace pendular::tables {

struct AccuracyReport {
  int points = 0;           // random (r, u*, d*) points evaluated where both sides have a bridge
  int skipped = 0;          // points where the reference or the table had no bridge (near rupture,
                            // or no admissible bridge)
  // Admissibility (bridge_table.h): points where the table answers no_admissible_bridge, and
  // points where table and solver disagree on whether an (admissible, stable) bridge exists
  // below rupture (near the region's boundary).
  int no_admissible_points = 0, mask_mismatches = 0;
  double max_rel_err_f = 0, p99_rel_err_f = 0;
  double max_rel_err_v = 0, p99_rel_err_v = 0;
  double max_rel_err_other = 0;   // delta1, delta2, S*, pi_rr, pi_zz (max over all)
  double max_rel_err_rupture = 0; // d*_rupt interpolated vs rupture()
  // Near-zero values: V* below small_v (absolute error reported instead of relative), F* minimum.
  double small_v = 1e-6;
  int small_v_points = 0;
  double max_abs_err_small_v = 0;
  double min_vstar = 0, min_fstar = 0;  // smallest reference values met
  double max_abs_err_v = 0, max_abs_err_f = 0;
};

// n_points random points of the table's domain: (r, u*) uniform in the table's coordinates
// (log r, log u* in scene mode) over the covered set, d* uniform in [0, d*_rupt) of the reference.
// Deterministic for a given seed and any thread count. Domain: non-empty table, n_points >= 1.
AccuracyReport measure_accuracy(const BridgeTable& table, int n_points, std::uint64_t seed,
                                int threads = 1);

}  // namespace pendular::tables
