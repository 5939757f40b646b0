// Pass 1 of the blocked kernel in SSE2 lanes (2 pairs, the x86-64 baseline: every CPU), and the
// portable integration. Compiled with the project's default flags.
#include "dem/integrate.inc"
#include "dem/pair_lanes.inc"
#include "dem/kernel_table.inc"

namespace pendular::dem::detail {
namespace {
template <class Law, bool kWet, bool kMeasure>
void pass(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b) {
  std::uint32_t q = q0;
  for (; q + 2 <= q1; q += 2) pair_lanes<Law, D2, kWet, false, kMeasure>(in, q, q - q0, b);
  for (; q < q1; ++q) pair_lanes<Law, double, kWet, false, kMeasure>(in, q, q - q0, b);
}
void integrate_portable(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                        bool measure, double* kin, double& max_u2, double& force_sum) {
  integrate_range_impl(P, pl, k, lo, hi, measure, kin, max_u2, force_sum);
}
}  // namespace
}  // namespace pendular::dem::detail

PENDULAR_DEM_DEFINE_KERNEL_TABLE(sse2, &integrate_portable, false, 8192)
