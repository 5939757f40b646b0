// One (r, u*) column of a table: the stable branch sampled at given values of the branch variable
// s = sqrt(1 - d*/d*_rupt) (s = 0 rupture, s = 1 contact), by direct solves along delta1.
//
// Continued branches. The paper admits delta1 in (0, 90 deg - theta] only (Section 2.1: larger
// delta1 would be concave bridges). At small u* and large r the stable branch reaches that end at
// a distance d*_end > 0, before contact: such an (r, u*) has no admissible contact bridge, and a
// pair there holds no meniscus (physics, not an error). A table still needs values at those nodes
// (and at the unreachable nodes just outside a scene's domain) for the interpolation of the
// neighbouring cells, so a column continues the branch past delta1 = 90 deg - theta with the same
// equations (the `fast` solver's closed-form profile, analytic in delta1 there too) down to
// d* = 0. Such values are interpolation support, never served as bridges: the table masks every
// query whose interpolated delta1 exceeds 90 deg - theta (see bridge_table.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pendular::tables::detail {

// Outputs per node, in this order. S* is not stored: S* = 2 pi_rr + pi_zz (paper Eq. 11). F* and
// V* here are the plain values (a continued node can have V* <= 0); the table stores what it
// interpolates (see TableData::log_fv).
enum Output : int { kF = 0, kV, kDelta1, kDelta2, kPiRR, kPiZZ, kOutputs };
using NodeValues = std::array<double, kOutputs>;

struct Column {
  bool ok = false;
  std::string error;            // why !ok
  double dstar_rupture = 0;
  double delta1_rupture_rad = 0, delta1_contact_rad = 0;
  // False if the contact bridge is a continued one (delta1_contact > 90 deg - theta): the (r, u*)
  // has no admissible contact bridge.
  bool contact_admissible = true;
  double dstar_end = 0;  // d* at delta1 = 90 deg - theta on the stable branch (> 0: not admissible)
  std::vector<NodeValues> values;  // one per requested s
  long long solves = 0;
};

// Domain: r in [1, 20], theta_rad in [0, 85 deg], ustar in [0, 2e4], every s in [0, 1].
// Error: each node is the solver's bridge at a delta1 whose s matches the request to ~1e-12;
// fails (ok = false, never throws) if rupture or contact cannot be found, or (admissible nodes)
// V* <= 0 or F* <= 0.
Column compute_column(double r, double theta_rad, double ustar, const std::vector<double>& s);

// The contact bridge's mean filling angle (delta1 + delta2)/2 in radians (of the continued contact
// bridge where the (r, u*) has no admissible one: then delta1 > 90 deg - theta >= 5 deg); negative
// on failure.
double contact_mean_filling_angle(double r, double theta_rad, double ustar);

}  // namespace pendular::tables::detail
