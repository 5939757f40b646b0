// Pass 1 of the blocked kernel in AVX2 lanes (4 pairs). Compiled with -mavx2 (no FMA: the
// products and sums round as in the portable build, so both paths give the same bits); called
// only for scenes whose lanes are avx2 (ForceInputs::simd, force_kernel.cpp).
#include "dem/integrate.inc"
#include "dem/pair_lanes.inc"

namespace pendular::dem::detail {

namespace {
template <class Law, bool kWet>
std::uint32_t pass(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b) {
  std::uint32_t q = q0;
  for (; q + 4 <= q1; q += 4) pair_lanes<Law, D4, kWet>(in, q, q - q0, b);
  return q - q0;
}
}  // namespace

std::uint32_t pair_pass_avx2(KernelLaw law, bool wet, const ForceInputs& in, std::uint32_t q0, std::uint32_t q1,
                             PairBuffer& b) {
  if (wet) return law == KernelLaw::kPaper ? pass<PaperLaw, true>(in, q0, q1, b) : pass<PeerLaw, true>(in, q0, q1, b);
  return law == KernelLaw::kPaper ? pass<PaperLaw, false>(in, q0, q1, b) : pass<PeerLaw, false>(in, q0, q1, b);
}

void integrate_range_avx2(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                          bool measure, double* kin, double& max_u2, double& force_sum) {
  integrate_range_impl(P, pl, k, lo, hi, measure, kin, max_u2, force_sum);
}

}  // namespace pendular::dem::detail
