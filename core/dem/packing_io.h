// Plain-text packings: first line `# cell Lx Ly Lz`, then `x y z r` per line, SI units, origin at 0.
#pragma once

#include <string>

#include "dem/particles.h"
#include "dem/periodic_cell.h"

namespace pendular::dem {

struct Packing {
  PeriodicCell cell;
  Particles particles;  // at rest, masses from density
};

// Throws std::runtime_error with the file and line on malformed input.
Packing load_packing(const std::string& path, double density_kg_m3 = 2650.0);
// Writes positions wrapped into the cell. Only orthorhombic cells fit the format: throws otherwise.
void save_packing(const std::string& path, const PeriodicCell& cell, const Particles& particles);

}  // namespace pendular::dem
