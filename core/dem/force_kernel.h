// The pair loop over a range of CSR rows (internal to Scene). Kept apart so that it can be
// compiled for several instruction sets with runtime dispatch (no -march: the binary stays
// portable, a CPU with AVX2/FMA gets the fused multiply-adds).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/contact_physics.h"
#include "dem/pair_state.h"
#include "dem/vec3.h"
#include "wet/capillary_params.h"

namespace pendular::dem::detail {

struct ForceInputs {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *inv_mass;
  const std::uint32_t* first;   // CSR row starts
  const std::uint32_t* packed;  // j | image << 27
  PairState* state;
  V3 shift[27];                 // Cartesian image vectors of the current cell
  double l[9];                  // velocity gradient, row-major
  LawParams params;
  double dt_s;
  // Capillary law (validated by Scene, mode != dry), or nullptr for the dry kernel.
  const wet::CapillaryParams* capillary = nullptr;
  wet::Meniscus* meniscus = nullptr;  // parallel to packed (PairList::meniscus); wet only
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

// A force/torque contribution to a particle owned by another thread, applied by its owner after
// the pair phase (in fixed thread order, so sums are reproducible for a given thread count).
struct ForeignContribution {
  std::uint32_t j;
  double f[6];  // fx, fy, fz, tx, ty, tz
};

enum class KernelLaw { kPaper, kPeer };

// Accumulates forces and torques of rows [ilo, ihi) into out (zeroed by the caller over
// [ilo, own_hi)). Partners j >= own_hi belong to other threads: their share goes to `foreign`.
// With in.capillary set, the wet instantiation adds the capillary force of every listed pair
// (see docs/wet.md); an out-of-domain pair sets sums.domain_error (its force is not applied).
void accumulate_rows(KernelLaw law, bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                     std::size_t ihi, std::size_t own_hi, std::vector<ForeignContribution>& foreign,
                     RowSums& sums);

}  // namespace pendular::dem::detail
