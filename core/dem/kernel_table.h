// The kernel entry points of one instruction set, chosen once per scene (Scene::simd()): one
// table per set, generated from one list (PENDULAR_DEM_ISAS) and, inside each, one entry per law
// (dem/law/laws.h). No per-pair or per-call CPU check: a scene holds its table.
#pragma once

#include <cstddef>
#include <cstdint>

#include "dem/kernel_io.h"
#include "dem/law/law_params.h"
#include "dem/simd.h"

namespace pendular::dem {
class PairList;
struct Particles;
}  // namespace pendular::dem

namespace pendular::dem::detail {

inline constexpr int kKernelLaws = kContactLawCount * kRollingModelCount;

// Pass 1 of the blocked kernel over pairs [q0, q1) of a block (every pair; the set's widest lanes,
// the rest with narrower ones): force, n x f_t and rolling moment of each into the buffer, the
// springs to the pair state (pair_lanes.inc).
using PairPassFn = void (*)(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b);
// Leapfrog update of particles [lo, hi) (integrate.inc). kin: the kinematics copy
// (ForceInputs::kin), its x, v and omega records updated for [lo, hi); nullptr: none kept.
using IntegrateFn = void (*)(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                             bool measure, double* kin, double& max_u2, double& force_sum);

struct KernelTable {
  Simd simd;
  PairPassFn dry[kKernelLaws];  // indexed by law_index(contact law, rolling model)
  PairPassFn wet[kKernelLaws];
  // The same passes for measuring steps: they also write the pairs' terms of the sums (b.terms).
  PairPassFn dry_measure[kKernelLaws];
  PairPassFn wet_measure[kKernelLaws];
  IntegrateFn integrate;
  // Whether the set's pass reads the kinematics records (ForceInputs::kin) rather than the arrays.
  bool reads_kinematics_records;
  // Dry unmeasured steps use the blocked kernel on chunks of at least this many pairs (measured,
  // docs/dem.md: on the 1,000-particle packing's 3,840 pairs the AVX2 blocked kernel lost to the
  // scalar one, the AVX-512 one wins).
  std::uint32_t blocked_min_pairs;
};

// The instruction sets with a table; each has a unit force_kernel_<set>.cpp compiled for it.
#define PENDULAR_DEM_ISAS(X) X(sse2) X(avx2) X(avx512)

#define PENDULAR_X(isa) extern const KernelTable kKernels_##isa;
PENDULAR_DEM_ISAS(PENDULAR_X)
#undef PENDULAR_X

// The table of a resolved set (never Simd::automatic); the CPU must have it (Scene checks).
const KernelTable& kernel_table(Simd s);

}  // namespace pendular::dem::detail
