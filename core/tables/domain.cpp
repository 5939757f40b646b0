// The covered (r, u*) domain and its boundaries.
#include <algorithm>
#include <cmath>

#include "tables/table_data.h"

namespace pendular::tables::detail {

bool cell_intersects_domain(const TableData& t, int i, int j, double tol) noexcept {
  if (t.spec.blanket) return true;
  // Scene: suction s covers u* in [lo, lo q] with r <= u* / lo. The cell [r0, r1] x [u0, u1]
  // meets it iff its u*-range overlaps [lo, lo q] and its smallest r is reachable at the
  // largest u* of the overlap (axes may be linear or logarithmic: compare unmapped values).
  const double r0 = t.ax_r.value(i);
  const double u0 = t.ax_u.value(j), u1 = t.ax_u.value(j + 1);
  for (double lo : t.ustar_lo) {
    const double ulo = std::max(u0, lo * (1 - tol)), uhi = std::min(u1, lo * t.ratio * (1 + tol));
    if (ulo <= uhi && r0 * lo <= uhi * (1 + tol)) return true;
  }
  return false;
}

}  // namespace pendular::tables::detail
