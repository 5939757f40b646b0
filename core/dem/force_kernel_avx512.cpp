// Pass 1 of the blocked kernel in AVX-512 lanes (8 pairs, then 4 for the rest of a block).
// Compiled with -mavx512f and -ffp-contract=off (no contraction into FMA: the products and sums round as in the
// portable build, so every path gives the same bits); called only for scenes whose lanes are avx512
// (force_kernel.cpp). Why 8 lanes: the pair's law is one long chain of dependent operations, two
// square roots and two divisions among them, and a 4-lane iteration is too large for the core to
// overlap the next one with it; 8 lanes do twice the pairs per trip along the same chain.
#include "dem/pair_lanes.inc"

namespace pendular::dem::detail {

namespace {
template <class Law, bool kWet>
std::uint32_t pass(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b) {
  std::uint32_t q = q0;
  for (; q + 8 <= q1; q += 8) pair_lanes<Law, D8, kWet, true>(in, q, q - q0, b);
  for (; q + 4 <= q1; q += 4) pair_lanes<Law, D4, kWet, true>(in, q, q - q0, b);
  return q - q0;
}
}  // namespace

std::uint32_t pair_pass_avx512(KernelLaw law, bool wet, const ForceInputs& in, std::uint32_t q0, std::uint32_t q1,
                               PairBuffer& b) {
  if (wet) return law == KernelLaw::kPaper ? pass<PaperLaw, true>(in, q0, q1, b) : pass<PeerLaw, true>(in, q0, q1, b);
  return law == KernelLaw::kPaper ? pass<PaperLaw, false>(in, q0, q1, b) : pass<PeerLaw, false>(in, q0, q1, b);
}

}  // namespace pendular::dem::detail
