// The hot loop's 4-byte pair entry (PairList::packed): the partner's index in the low 27 bits, the
// periodic image code in the high 5. Apart from pair_list.h so that the kernel's SIMD units need
// not include Eigen (whose headers refuse -mavx512f without -mfma).
#pragma once

#include <cstdint>

namespace pendular::dem {

inline constexpr std::uint32_t kPackedIndexBits = 27;
inline constexpr std::uint32_t kPackedIndexMask = (1u << kPackedIndexBits) - 1;

}  // namespace pendular::dem
