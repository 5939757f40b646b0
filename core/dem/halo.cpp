#include "dem/halo.h"

namespace pendular::dem::detail {

void add_halo(const HaloView& h, double* fx, double* fy, double* fz, double* tx, double* ty, double* tz,
              std::size_t lo, std::size_t hi) {
  if (h.ntargets == 0) return;
  std::size_t a = 0, b = h.ntargets;  // first target >= lo
  while (a < b) {
    const std::size_t m = (a + b) / 2;
    if (h.targets[m] < lo) {
      a = m + 1;
    } else {
      b = m;
    }
  }
  for (; a < h.ntargets && h.targets[a] < hi; ++a) {
    const std::uint32_t p = h.targets[a];
    for (std::uint32_t k = h.first[a]; k < h.first[a + 1]; ++k) {
      const double* v = h.slots + kSlotDoubles * h.list[k];
      fx[p] += v[0]; fy[p] += v[1]; fz[p] += v[2];
      tx[p] += v[3]; ty[p] += v[4]; tz[p] += v[5];
    }
  }
}

}  // namespace pendular::dem::detail
