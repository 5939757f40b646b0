// The covered (r, u*) domain and its boundaries.
#include <algorithm>
#include <cmath>

#include "tables/table_data.h"

namespace pendular::tables::detail {

bool domain_contains(const TableData& t, double r, double u, double tol) noexcept {
  // Written as positive checks so that NaN fails every one of them.
  if (!(r >= 1 - tol)) return false;
  if (t.spec.blanket) return r <= t.r_max * (1 + tol) && u >= 0 && u <= t.ustar_max * (1 + tol);
  for (double lo : t.ustar_lo)
    if (u >= lo * (1 - tol) && u <= lo * t.ratio * (1 + tol) && r * lo <= u * (1 + tol)) return true;
  return false;
}

bool cell_intersects_domain(const TableData& t, int i, int j, double tol) noexcept {
  if (t.spec.blanket) return true;
  // Scene: mapped coordinates x = log r, y = log u*; suction s covers y in [A, A + log q],
  // x <= y - A, with A = log(u*_lo).
  const double x0 = t.ax_r.node(i);
  const double y0 = t.ax_u.node(j), y1 = t.ax_u.node(j + 1);
  const double lq = std::log(t.ratio);
  for (double lo : t.ustar_lo) {
    const double a = std::log(lo);
    const double ylo = std::max(y0, a - tol), yhi = std::min(y1, a + lq + tol);
    if (ylo <= yhi && x0 <= yhi - a + tol) return true;
  }
  return false;
}

}  // namespace pendular::tables::detail
