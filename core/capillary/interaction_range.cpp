#include "capillary/interaction_range.h"

#include <algorithm>
#include <cmath>

#include "tables/table_data.h"

namespace pendular::capillary {

double interaction_range_factor(MeniscusMode mode, const tables::BridgeTable& table) {
  if (mode == MeniscusMode::dry || mode == MeniscusMode::contacts_only) return 0.0;
  if (table.empty()) return 0.0;
  double dmax = 0.0;
  // Node values: the table's own data, exact at nodes.
  const tables::detail::TableData& d = *table.data();
  for (std::size_t c = 0; c < d.column_built.size(); ++c)
    if (d.column_built[c]) dmax = std::max(dmax, std::exp(d.log_rupture[c]));
  // Between nodes: a dense sample of the interpolant over the covered box (out-of-domain points
  // return 0 and do not count).
  constexpr int kN = 129;
  const double r_hi = table.r_max(), u_lo = table.ustar_min(), u_hi = table.ustar_max();
  for (int i = 0; i < kN; ++i) {
    const double r = 1.0 + (r_hi - 1.0) * i / (kN - 1);
    for (int j = 0; j < kN; ++j) {
      const double u = u_lo + (u_hi - u_lo) * j / (kN - 1);
      dmax = std::max(dmax, table.rupture_distance(r, u));
    }
  }
  return dmax * (1.0 + 1e-3);
}

}  // namespace pendular::capillary
