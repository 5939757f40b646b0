// One (r, u*) column of a table: the stable branch sampled at given values of the branch variable
// s = sqrt(1 - d*/d*_rupt) (s = 0 rupture, s = 1 contact), by direct solves along delta1.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pendular::tables::detail {

// Stored outputs per node, in this order. F* and V* as logarithms (relative accuracy for tiny
// values), the rest as values. S* is not stored: S* = 2 pi_rr + pi_zz (paper Eq. 11).
enum Output : int { kLogF = 0, kLogV, kDelta1, kDelta2, kPiRR, kPiZZ, kOutputs };
using NodeValues = std::array<double, kOutputs>;

struct Column {
  bool ok = false;
  std::string error;            // why !ok
  double dstar_rupture = 0;
  double delta1_rupture_rad = 0, delta1_contact_rad = 0;
  std::vector<NodeValues> values;  // one per requested s
  // With allow_partial: false for requested s beyond the branch's end. At small u* and large r
  // the stable branch can end (delta1 = 90 deg - theta) at a distance d*_min > 0 before contact.
  std::vector<std::uint8_t> present;
  double dstar_min = 0;  // smallest distance of the branch (0 when it reaches contact)
  long long solves = 0;
};

// Domain: r in [1, 20], theta_rad in [0, 85 deg], ustar in [0, 2e4], every s in [0, 1].
// Error: each node is the solver's bridge at a delta1 whose s matches the request to ~1e-12;
// fails (ok = false, never throws) if rupture or contact cannot be found or V* <= 0.
// allow_partial: a branch that ends before contact is not an error (see Column::present).
Column compute_column(double r, double theta_rad, double ustar, const std::vector<double>& s,
                      bool allow_partial = false);

// The contact bridge's mean filling angle (delta1 + delta2)/2 in radians; negative on failure.
double contact_mean_filling_angle(double r, double theta_rad, double ustar);

}  // namespace pendular::tables::detail
