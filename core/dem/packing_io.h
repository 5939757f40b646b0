// Packings from files: Pendular's xyzr text (first line `# cell Lx Ly Lz`, then `x y z r` per
// line, SI units, origin at 0; what pendular-run isotropic --save writes) and LAMMPS data files of
// atom_style sphere (`Atoms # sphere` rows `id type diameter density x y z [ix iy iz]`, the box
// from `xlo xhi`, `ylo yhi`, `zlo zhi` and optionally `xy xz yz`, moved to the origin; atoms in
// id order). The format is told from the content: a first line `# cell ...` is xyzr, anything else
// is read as a LAMMPS data file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/particles.h"
#include "dem/periodic_cell.h"

namespace pendular::dem {

struct Packing {
  PeriodicCell cell;
  Particles particles;  // at rest, masses from density
  // Read from a file: where each particle came from, for error messages ("line 12", "atom 230");
  // empty for a generated packing.
  std::vector<std::int64_t> source;
  bool lammps = false;
  // The particles' density when the file gives one (LAMMPS: one value for every atom), kg/m^3.
  std::optional<double> file_density_kg_m3;

  // "line 12" / "atom 230" / "particle 7" (generated): how a message names particle index i.
  std::string name_of(std::size_t i) const;
};

// Parses `text`; `name` (a file name) starts every error. Throws std::runtime_error
// "<name>:<line>: <what was expected>" on malformed input (no particles, a non-positive or
// non-finite radius or length, a LAMMPS file of another atom style, atoms of several densities,
// duplicate or missing atoms). Masses from density_kg_m3 (a LAMMPS file's own density is returned
// in file_density_kg_m3, not applied).
Packing parse_packing(std::string_view text, const std::string& name, double density_kg_m3 = 2650.0);
// Reads and parses a file (at most max_bytes; larger files are refused with their size).
Packing load_packing(const std::string& path, double density_kg_m3 = 2650.0,
                     std::size_t max_bytes = std::size_t{1} << 30);
// Writes positions wrapped into the cell. Only orthorhombic cells fit the format: throws otherwise.
void save_packing(const std::string& path, const PeriodicCell& cell, const Particles& particles);

// What a protocol can start from: every centre inside the cell (reduced coordinates in [0, 1],
// 1e-9 tolerance), finite positive radii, and no pair overlapping by more than
// max_overlap_fraction of its smaller radius (a linear contact law turns a deep overlap into a
// violent repulsion; duplicates are overlaps too). Returns the first problem, naming the particles
// (Packing::name_of), or nullopt. Cost: O(N) with a bin grid.
std::optional<std::string> check_packing(const Packing& p, double max_overlap_fraction);

// Mass-weighted median diameter of a packing (the d50 of its grading), m.
double median_diameter_m(const Particles& p);

}  // namespace pendular::dem
