// Public API of scene bridge tables (namespace pendular::tables): precomputed Laplace-Young
// capillary bridges interpolated during DEM steps.
//
//   std::optional<InputError> validate(const TableSpec&)                          -- spec.h
//   std::string spec_key(const TableSpec&)                                          -- spec.h
//   std::optional<BridgeTable> BridgeTable::build(spec, threads, progress, &error)  -- bridge_table.h
//   BridgeValues BridgeTable::lookup(r, ustar, dstar)                               -- bridge_table.h
//   serialize() / BridgeTable::deserialize(bytes, &error)                           -- bridge_table.h
//   AccuracyReport measure_accuracy(table, n_points, seed, threads)                 -- accuracy.h
//   ExportResult export_csv(table, dir), export_yade(table, dir, u*min, u*max, n)   -- export.h
//
// Units: SI in TableSpec (names *_m, *_pa, *_n_per_m); everything else dimensionless as in the
// paper (lengths / R2, R2 the larger radius, r = R2/R1 >= 1, u* = u_c R2/gamma,
// F* = F/(2 pi gamma R2), V* = V/R2^3), angles in radians in BridgeValues.
// Nothing here throws on bad input; errors are returned.
#pragma once

#include "tables/accuracy.h"
#include "tables/bridge_table.h"
#include "tables/export.h"
#include "tables/spec.h"
