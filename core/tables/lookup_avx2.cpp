// The AVX2 + FMA lookup kernels, compiled with -mavx2 -mfma; used only on CPUs with both
// (lookup_kernels()).
#include "tables/lookup_kernels.inc"

namespace pendular::tables::detail {
namespace {
PENDULAR_TABLE_KERNELS(avx2, sum6_avx2, sum1_avx2)
}  // namespace

const LookupKernels kLookupAvx2Fma{"avx2_fma", &lookup_avx2, &force_avx2, &rupture_avx2, &outputs_avx2};

}  // namespace pendular::tables::detail
