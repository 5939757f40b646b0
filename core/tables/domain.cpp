// The covered (r, u*) domain and its boundaries.
#include <algorithm>
#include <cmath>
#include <numbers>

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

void set_domain(TableData& t, double blanket_ustar_max) {
  const TableSpec& spec = t.spec;
  t.theta_rad = spec.theta_deg * std::numbers::pi / 180.0;
  t.ratio = spec.rmax_m / spec.rmin_m;
  t.r_max = t.ratio;
  t.ustar_lo.clear();
  // A degenerate range (monodisperse scene, single suction) gets a sliver of width 1e-6 so that
  // every axis has two nodes; the domain check itself stays exact.
  constexpr double kSliver = 1e-6;
  const int nr = t.ax_r.n, nu = t.ax_u.n;
  if (spec.blanket) {
    t.ustar_min = 0;
    t.ustar_max = blanket_ustar_max;
    // The paper's box, on the scene's kind of axes: log r, and log(1 + u*) since u* starts at 0.
    // (The paper's own layout, uniform in u* with 350 intervals, cannot meet any target: near
    // u* = 0 the bridges change on a scale of u* ~ 1, far below u*max / 350, and refining the
    // uniform axis did not bring the validation error below 0.7 in development.)
    t.ax_r = Axis{true, 0.0, std::max(log_pos(t.ratio), kSliver), nr};
    t.ax_u = Axis{true, 0.0, log_pos(blanket_ustar_max + 1), nu, 1.0};
  } else {
    for (double u : spec.suctions_pa) t.ustar_lo.push_back(u * spec.rmin_m / spec.gamma_n_per_m);
    std::sort(t.ustar_lo.begin(), t.ustar_lo.end());
    t.ustar_lo.erase(std::unique(t.ustar_lo.begin(), t.ustar_lo.end()), t.ustar_lo.end());
    t.ustar_min = t.ustar_lo.front();
    t.ustar_max = t.ustar_lo.back() * t.ratio;
    // Log axes: bridge quantities behave like powers of r and u*, and the scene's domain
    // r <= u* / u*_lo is a triangle with straight edges. (Linear axes would spare the lookup two
    // logs but need 7x the nodes for the paper's scene at 1e-4, and the Moebius map
    // (v - m)/(v + m), m the geometric centre of the range, nearly log and one division, 3.5x to
    // 5x: measured; d*_rupt, a near power law, is what needs log axes.) The log is log_pos, an
    // inline log that the lookup uses too.
    t.ax_r = Axis{true, 0.0, std::max(log_pos(t.ratio), kSliver), nr};
    const double ylo = log_pos(t.ustar_min);
    t.ax_u = Axis{true, ylo, std::max(log_pos(t.ustar_max), ylo + kSliver), nu};
  }
}

}  // namespace pendular::tables::detail
