// A random loose cloud of non-overlapping spheres in a cubic periodic cell: the starting point of
// isotropic compaction. Reproducible for a given seed.
#pragma once

#include <cstdint>

#include "dem/packing_io.h"
#include "dem/psd.h"

namespace pendular::dem {

struct CloudSpec {
  std::size_t particles = 1000;
  double solid_fraction = 0.25;  // of the cloud; random sequential placement is easy below ~0.3
  double density_kg_m3 = 2650.0;
  std::uint64_t seed = 1;
};

// Throws std::runtime_error if a sphere cannot be placed after many attempts.
Packing make_loose_cloud(const CloudSpec& spec, const ParticleSizeDistribution& psd);

}  // namespace pendular::dem
