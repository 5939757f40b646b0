// The dry blocked kernel integrates a block's particles right after the block's scatter pass,
// while their data are in L1. A particle's force is complete once its own row is done (every
// contribution of its chunk comes from rows <= i, the list being half with j > i) and its halo
// slots are written, and no later row reads it; the exceptions (`deferred`) are particles with a
// slot from another thread's chunk, integrated after the barrier. (A thread takes its chunks in
// order, so slots from its own earlier chunks are written by then.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

#include "dem/halo.h"
#include "dem/kernel_table.h"

namespace pendular::dem::detail {

struct FusedIntegration {
  IntegrateFn integrate = nullptr;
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

}  // namespace pendular::dem::detail
