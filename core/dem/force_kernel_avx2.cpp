// Pass 1 of the blocked kernel in AVX2 lanes (4 pairs; the rest of a block with 2 and 1), and the
// integration, compiled with -mavx2 (no FMA: products and sums round as in the portable build, so
// every set gives the same bits). Used only for scenes whose lanes are avx2 (or avx512: its
// integration), on CPUs that have them.
#include "dem/integrate.inc"
#include "dem/pair_lanes.inc"
#include "dem/kernel_table.inc"

namespace pendular::dem::detail {
namespace {
template <class Law, bool kWet, bool kMeasure>
void pass(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b) {
  std::uint32_t q = q0;
  for (; q + 4 <= q1; q += 4) pair_lanes<Law, D4, kWet, false, kMeasure>(in, q, q - q0, b);
  for (; q + 2 <= q1; q += 2) pair_lanes<Law, D2, kWet, false, kMeasure>(in, q, q - q0, b);
  for (; q < q1; ++q) pair_lanes<Law, double, kWet, false, kMeasure>(in, q, q - q0, b);
}
}  // namespace
// Also the AVX-512 table's integration (that unit includes no Eigen: see its comment).
void integrate_avx2(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                    bool measure, double* kin, double& max_u2, double& force_sum) {
  integrate_range_impl(P, pl, k, lo, hi, measure, kin, max_u2, force_sum);
}
}  // namespace pendular::dem::detail

PENDULAR_DEM_DEFINE_KERNEL_TABLE(avx2, &integrate_avx2, false, 8192)
