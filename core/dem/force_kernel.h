// The pair loop over a range of CSR rows (internal to Scene). Kept apart so that it can be
// compiled for several instruction sets with runtime dispatch (no -march: the binary stays
// portable, a CPU with AVX2/FMA gets the fused multiply-adds).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/contact_physics.h"
#include "dem/pair_state.h"
#include "dem/particles.h"
#include "dem/simd.h"
#include "dem/vec3.h"
#include "wet/capillary_params.h"

namespace pendular::dem {
class PairList;
}

namespace pendular::dem::detail {

// Hot copy of the kinematics, one 96-byte record per particle, 32-byte aligned: x y z r | vx vy
// vz 1/m | wx wy wz 0 (the AVX-512 lanes load a record's four doubles at once; Scene keeps it).
inline constexpr std::size_t kKinStride = 12;

struct ForceInputs {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *inv_mass;
  const std::uint32_t* first;   // CSR row starts
  const std::uint32_t* packed;  // j | image << 27
  const std::uint32_t* owner;   // i of each pair (PairList::owner)
  const double* kin = nullptr;           // kKinStride doubles per particle (AVX-512 lanes only)
  const double* reduced_mass = nullptr;  // PairList::reduced_mass, or nullptr (the kernel divides)
  PairState* state;
  V3 shift[27];                 // Cartesian image vectors of the current cell
  double shift_x[27], shift_y[27], shift_z[27];  // the same by component (the SIMD lanes gather them)
  double l[9];                  // velocity gradient, row-major
  LawParams params;
  double dt_s;
  // Capillary law (validated by Scene, mode != dry), or nullptr for the dry kernel.
  const wet::CapillaryParams* capillary = nullptr;
  wet::Meniscus* meniscus = nullptr;  // parallel to packed (PairList::meniscus); wet only
  BridgeCache* bridge = nullptr;      // parallel to packed (PairList::bridge); wet only
  bool lookup_apart = false;          // wet: mode all_admissible (every pair apart is looked up)
  // Dry unmeasured steps: 0 automatic (blocked_min_pairs()), 1 always scalar, 2 always blocked.
  int dry_kernel = 0;
  // The scene's lanes (resolved: never automatic; the CPU has them).
  Simd simd = Simd::sse2;
  // Parallel to packed: the pair's halo slot, or kNoSlot when its partner is in the row's chunk.
  const std::uint32_t* slot_of = nullptr;
  double* slots = nullptr;  // kSlotDoubles per slot, written by the rows that own them
};

struct ForceOutputs {
  double *fx, *fy, *fz, *tx, *ty, *tz;
};

// Measuring-step sums of one thread.
struct RowSums {
  double moment[9] = {};  // sum f2 (x) l, row-major
  double stiffness[3] = {};
  double force_sum = 0.0;
  double energy = 0.0;
  std::int64_t contacts = 0;
  // Wet kernel only.
  double capillary_moment[9] = {};  // sum f2_cap (x) l, row-major (f2_cap the capillary force on 2)
  std::int64_t menisci = 0;         // pairs holding a meniscus after this step's call
  // First pair (row order) whose (r, u*) the bridge table does not cover: the step must not go on.
  bool domain_error = false;
  std::uint32_t error_i = 0, error_j = 0;  // particle indices
};

// The halo of a chunk (Scene's fixed decomposition): a row's contribution to a particle of a later
// chunk goes, whole, to the pair's slot (six doubles: force and torque on that particle), and the
// particle adds its slots in ascending slot order after its own chunk's contributions. Slots are
// numbered in pair order, so that order is chunk order, then row order: fixed by the list alone.
inline constexpr std::uint32_t kNoSlot = 0xffffffffu;
inline constexpr std::size_t kSlotDoubles = 6;

struct HaloView {
  // The particles with slots, ascending, and theirs: list[first[k] .. first[k+1]) for targets[k].
  const std::uint32_t* targets = nullptr;
  std::size_t ntargets = 0;
  const std::uint32_t* first = nullptr;   // ntargets + 1
  const std::uint32_t* list = nullptr;    // slot numbers, ascending per target
  const double* slots = nullptr;          // kSlotDoubles per slot: fx fy fz tx ty tz
};

// Adds their slots to the particles of [lo, hi) that have some.
inline void add_halo(const HaloView& h, double* fx, double* fy, double* fz, double* tx, double* ty, double* tz,
                     std::size_t lo, std::size_t hi) {
  if (h.ntargets == 0) return;
  std::size_t a = 0, b = h.ntargets;  // first target >= lo
  while (a < b) {
    const std::size_t m = (a + b) / 2;
    if (h.targets[m] < lo) a = m + 1; else b = m;
  }
  for (; a < h.ntargets && h.targets[a] < hi; ++a) {
    const std::uint32_t p = h.targets[a];
    for (std::uint32_t k = h.first[a]; k < h.first[a + 1]; ++k) {
      const double* v = h.slots + kSlotDoubles * h.list[k];
      fx[p] += v[0]; fy[p] += v[1]; fz[p] += v[2];
      tx[p] += v[3]; ty[p] += v[4]; tz[p] += v[5];
    }
  }
}

enum class KernelLaw { kPaper, kPeer };

// Per-pair results of one block of the blocked kernel (force_kernel.cpp): force on the first
// particle and n x f_t, zero for a pair apart. Wet: the pairs pass 1 left to the capillary pass.
inline constexpr std::uint32_t kBlock = 256;
struct PairBuffer {
  std::uint32_t slow[kBlock];  // pair indices q, ascending
  std::uint32_t nslow = 0;
  alignas(64) double fx[kBlock];
  alignas(64) double fy[kBlock];
  alignas(64) double fz[kBlock];
  alignas(64) double tx[kBlock];
  alignas(64) double ty[kBlock];
  alignas(64) double tz[kBlock];
};

// Dry unmeasured steps use the blocked kernel when a thread's rows hold at least
// blocked_min_pairs() pairs: kBlockedMinPairs with SSE2 or AVX2 lanes, kBlockedMinPairsAvx512 with
// AVX-512 lanes (measured with dem_bench --kernels, docs/dem.md: on the 1,000-particle packing's
// 3,840 pairs the AVX2 blocked kernel lost to the scalar one, the AVX-512 one wins).
inline constexpr std::uint32_t kBlockedMinPairs = 8192;
inline constexpr std::uint32_t kBlockedMinPairsAvx512 = 3072;
std::uint32_t blocked_min_pairs(Simd simd);

// Pass 1 over pairs [q0, q0 + 4 floor((q1 - q0) / 4)) in AVX2 lanes (force_kernel_avx2.cpp);
// returns how many pairs it did (the caller does the rest). Only with ForceInputs::simd avx2. wet: the
// capillary part of pass 1 (pair_lanes.inc, in.capillary set).
std::uint32_t pair_pass_avx2(KernelLaw law, bool wet, const ForceInputs& in, std::uint32_t q0, std::uint32_t q1,
                             PairBuffer& b);
// The same in AVX-512 lanes (force_kernel_avx512.cpp): pairs [q0, q0 + 4 floor((q1 - q0) / 4)),
// 8 at a time, then 4. Only with ForceInputs::simd avx512.
std::uint32_t pair_pass_avx512(KernelLaw law, bool wet, const ForceInputs& in, std::uint32_t q0, std::uint32_t q1,
                               PairBuffer& b);
// Constants of one integration step.
struct StepConsts {
  double dt, alpha;
  double l[9];  // velocity gradient
  double m[9];  // affine map from the list build to the end of this step
};

// Leapfrog update of particles [lo, hi) (integrate.inc) in AVX2 lanes; only where the CPU has AVX2.
// kin: the kinematics copy (ForceInputs::kin), its x, v and omega records updated for [lo, hi);
// nullptr: none kept.
void integrate_range_avx2(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                          bool measure, double* kin, double& max_u2, double& force_sum);


// A particle's force is complete once its own row is done (every contribution of its chunk comes
// from rows <= i, the list being half with j > i) and its halo slots are written, and no later row
// reads it. So the dry blocked kernel integrates each block's particles right after the block's
// scatter pass, halo added, while their data are in L1, except those in `deferred`: particles with a
// slot from another thread's chunk, which are integrated after the barrier. (A thread takes its
// chunks in order, so slots from its own earlier chunks are written by then.)
struct FusedIntegration {
  using Integrate = void (*)(Particles&, const PairList&, const StepConsts&, std::size_t lo, std::size_t hi,
                             bool measure, double* kin, double& max_u2, double& force_sum);
  Integrate integrate = nullptr;
  Particles* particles = nullptr;
  const PairList* pairs = nullptr;
  const StepConsts* consts = nullptr;
  double* kin = nullptr;
  const HaloView* halo = nullptr;
  // Sorted, disjoint runs [first, second) of particles to leave for after the barrier.
  const std::pair<std::uint32_t, std::uint32_t>* deferred = nullptr;
  std::size_t ndeferred = 0;
  double max_u2 = 0.0;  // out: over the particles integrated here
  bool done = false;    // out: the kernel integrated [ilo, ihi) minus deferred
};

// Accumulates forces and torques of rows [ilo, ihi) into out (zeroed by the caller over
// [ilo, own_hi)). Partners j >= own_hi belong to later chunks: their share goes to the pair's halo
// slot (in.slot_of, in.slots), written for every such pair listed, zero when apart.
// With in.capillary set, the wet instantiation adds the capillary force of every listed pair
// (see docs/wet.md); an out-of-domain pair sets sums.domain_error (its force is not applied).
// fused (optional, dry unmeasured steps only): see FusedIntegration; fused->done says whether
// the kernel integrated (the blocked kernel does; the scalar one leaves it to the caller).
void accumulate_rows(KernelLaw law, bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                     std::size_t ihi, std::size_t own_hi, RowSums& sums, FusedIntegration* fused = nullptr);

}  // namespace pendular::dem::detail
