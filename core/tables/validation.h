// Cross-validation of a table against direct solves at midpoints: along each direction alone
// (the other coordinates at nodes, which isolates that direction's interpolation error) and at
// cell centres (all three at midpoints: the table's error estimate).
#pragma once

#include "tables/table_data.h"

namespace pendular::tables::detail {

struct Validation {
  double err_r = 0, err_u = 0, err_s = 0;  // max relative error of F*, V* per direction
  double err_centre = 0;                   // at cell centres
  int centre_points = 0;
  long long solves = 0;
};

// Errors are measured in distance: at d* = d*_rupt,true (1 - sigma^2) for sigma at s-midpoints
// (or s-nodes) plus sigma = 0.01 and 0.03 close to rupture, where an error eps in the
// interpolated d*_rupt matters most (it shifts s by ~eps / (2 sigma)). A query beyond the table's
// rupture is compared with the table's rupture bridge.
// blanket: the r and u* directions are fixed by the paper's layout and not measured alone.
Validation validate_table(const TableData& t, int threads, bool blanket);

// Relative errors of F* and V* of the table at (x, y) against a direct column at sigma values.
// Returns the max; adds the solves spent.
double probe_error(const TableData& t, double x, double y, const std::vector<double>& sigma,
                   long long* solves);

}  // namespace pendular::tables::detail
