// The pair phase of a step over a range of CSR rows (internal to Scene): the scalar rows
// (measuring steps, small dry chunks) and the blocked kernel (pass 1 in the scene's SIMD lanes
// through its KernelTable, the capillary pass, the scatter pass, the fused integration).
#pragma once

#include <cstddef>

#include "dem/fused_integration.h"
#include "dem/kernel_io.h"

namespace pendular::dem::detail {

// Accumulates forces and torques of rows [ilo, ihi) into out (zeroed by the caller over
// [ilo, own_hi)). Partners j >= own_hi belong to later chunks: their share goes to the pair's halo
// slot (in.slot_of, in.slots), written for every such pair with a force (the caller zeroes slots).
// With in.capillary set, the wet kernel adds the capillary force of every listed pair (see
// docs/wet.md); an out-of-domain pair sets sums.domain_error (its force is not applied).
// fused (optional, dry unmeasured steps only): see FusedIntegration; fused->done says whether
// the kernel integrated (the blocked kernel does; the scalar one leaves it to the caller).
void accumulate_rows(bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo, std::size_t ihi,
                     std::size_t own_hi, RowSums& sums, FusedIntegration* fused = nullptr);

}  // namespace pendular::dem::detail
