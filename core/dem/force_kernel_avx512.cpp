// Pass 1 of the blocked kernel in AVX-512 lanes (8 pairs, then 4, 2, 1 for the rest of a block).
// Compiled with -mavx512f/dq/vl and -ffp-contract=off (no contraction into FMA: the products and
// sums round as in the portable build, so every set gives the same bits); used only for scenes
// whose lanes are avx512. Why 8 lanes: the pair's law is one long chain of dependent operations,
// two square roots and two divisions among them, and a 4-lane iteration is too large for the core
// to overlap the next one with it; 8 lanes do twice the pairs per trip along the same chain.
// The lanes read the kinematics records (kKin). The unit includes no Eigen (whose headers refuse
// -mavx512f without -mfma): its integration is the AVX2 unit's.
#include "dem/pair_lanes.inc"
#include "dem/kernel_table.inc"

namespace pendular::dem::detail {
void integrate_avx2(Particles& P, const PairList& pl, const StepConsts& k, std::size_t lo, std::size_t hi,
                    bool measure, double* kin, double& max_u2, double& force_sum);
namespace {
template <class Law, bool kWet, bool kMeasure>
void pass(const ForceInputs& in, std::uint32_t q0, std::uint32_t q1, PairBuffer& b) {
  std::uint32_t q = q0;
  for (; q + 8 <= q1; q += 8) pair_lanes<Law, D8, kWet, true, kMeasure>(in, q, q - q0, b);
  for (; q + 4 <= q1; q += 4) pair_lanes<Law, D4, kWet, true, kMeasure>(in, q, q - q0, b);
  for (; q + 2 <= q1; q += 2) pair_lanes<Law, D2, kWet, false, kMeasure>(in, q, q - q0, b);
  for (; q < q1; ++q) pair_lanes<Law, double, kWet, false, kMeasure>(in, q, q - q0, b);
}
}  // namespace
}  // namespace pendular::dem::detail

PENDULAR_DEM_DEFINE_KERNEL_TABLE(avx512, &integrate_avx2, true, 3072)
