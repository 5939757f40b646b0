// Cross-validation of a table against direct solves at midpoints: along each direction alone
// (the other coordinates at nodes, which isolates that direction's interpolation error) and at
// cell centres (all three at midpoints: the table's error estimate).
#pragma once

#include <algorithm>

#include "tables/table_data.h"

namespace pendular::tables::detail {

// Admissibility at probe points (delta1 <= 90 deg - theta, column.h), table against solver.
struct MaskCheck {
  int points = 0;       // probe points where the solver's bridge is not admissible
  int mismatches = 0;   // probe points where table and solver disagree
  double band_rad = 0;  // largest |delta1_solver - (90 deg - theta)| at a mismatch
  void merge(const MaskCheck& o) {
    points += o.points;
    mismatches += o.mismatches;
    band_rad = std::max(band_rad, o.band_rad);
  }
};

struct Validation {
  double err_r = 0, err_u = 0, err_s = 0;  // max relative error of F*, V* per direction
  double err_centre = 0;                   // at cell centres
  int centre_points = 0;
  MaskCheck mask;                          // at cell centres
  long long solves = 0;
};

// Errors are measured in distance: at d* = d*_rupt,true (1 - sigma^2) for sigma at s-midpoints
// (or s-nodes) plus sigma = 0.01 and 0.03 close to rupture, where an error eps in the
// interpolated d*_rupt matters most (it shifts s by ~eps / (2 sigma)). A query beyond the table's
// rupture is compared with the table's rupture bridge.
Validation validate_table(const TableData& t, int threads);

// Relative errors of F* and V* of the table at (x, y) against a direct column at sigma values,
// at the points where the table or the solver has an admissible bridge (elsewhere neither serves
// a value). Returns the max (1 if the reference column fails); adds the solves spent and, if
// `mask` is set, the admissibility comparison.
double probe_error(const TableData& t, double x, double y, const std::vector<double>& sigma,
                   long long* solves, MaskCheck* mask = nullptr);

}  // namespace pendular::tables::detail
