#include "dem/kernel_table.h"

#include <stdexcept>

namespace pendular::dem::detail {

const KernelTable& kernel_table(Simd s) {
  switch (s) {
#define PENDULAR_X(isa) \
  case Simd::isa: return kKernels_##isa;
    PENDULAR_DEM_ISAS(PENDULAR_X)
#undef PENDULAR_X
    case Simd::automatic: break;
  }
  throw std::invalid_argument("kernel_table: lanes must be resolved (not automatic)");
}

}  // namespace pendular::dem::detail
