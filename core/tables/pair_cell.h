// The part of a table's force lookup that depends on (r, u*) alone: the (r, u*) cell, its cubic
// Hermite bases and the interpolated d*_rupt. A plain aggregate with no dependencies, so that a
// DEM pair list can keep one per pair (dem::LookupCell) without including the table.
#pragma once

#include <cstdint>

namespace pendular::tables {

// Made by BridgeTable::pair_cell(r, u*); used by BridgeTable::lookup_force(cell, d*), which returns
// the bits lookup_force(r, u*, d*) would. The fields are the lookup kernels' own: treat them as
// opaque. A cell is meaningful only for the table (and process) that made it.
struct PairCell {
  double bx[2][2] = {}, by[2][2] = {};  // Hermite bases along r and u*
  double inv_dstar_rupture = 0, dstar_rupture = 0;
  std::uint64_t column = 0;  // the cell's first corner column
  std::uint8_t cls = 0;      // the cell's class; 0: (r, u*) not covered
};

}  // namespace pendular::tables
