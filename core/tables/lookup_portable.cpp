// The portable lookup kernels (2-wide SSE2 vectors on x86-64, default flags).
#include "tables/lookup_kernels.inc"

namespace pendular::tables::detail {
namespace {
PENDULAR_TABLE_KERNELS(generic, sum6_generic, sum1_generic)
}  // namespace

const LookupKernels kLookupPortable{"portable", &lookup_generic, &force_generic, &rupture_generic,
                                    &outputs_generic};

const LookupKernels& lookup_kernels() noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  static const LookupKernels& chosen =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? kLookupAvx2Fma : kLookupPortable;
  return chosen;
#else
  return kLookupPortable;
#endif
}

}  // namespace pendular::tables::detail
