// The halo of a chunk (Scene's fixed decomposition, kParticlesPerChunk): a row's contribution to a
// particle of a later chunk goes, whole, to the pair's slot (six doubles: force and torque on that
// particle), and the particle adds its slots in ascending slot order after its own chunk's
// contributions. Slots are numbered in pair order, so that order is chunk order, then row order:
// fixed by the list alone, never by the thread count.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pendular::dem::detail {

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

// Adds their slots to the particles of [lo, hi) that have some. Portable code only (halo.cpp).
void add_halo(const HaloView& h, double* fx, double* fy, double* fz, double* tx, double* ty, double* tz,
              std::size_t lo, std::size_t hi);

}  // namespace pendular::dem::detail
