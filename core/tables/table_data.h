// Internal representation of a BridgeTable (core/tables only): grid axes, domain, node values
// and the derived Hermite data the lookup evaluates.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tables/bridge_table.h"
#include "tables/column.h"

namespace pendular::tables::detail {

// A uniform grid in a mapped coordinate c: c = v (linear) or c = log(v) (log).
struct Axis {
  bool log_map = false;
  double lo = 0, hi = 1;  // range of c
  int n = 2;              // nodes, >= 2
  double h() const { return (hi - lo) / (n - 1); }
  double map(double v) const { return log_map ? std::log(v) : v; }
  double unmap(double c) const { return log_map ? std::exp(c) : c; }
  double node(int i) const { return i == n - 1 ? hi : lo + i * h(); }
  double value(int i) const { return unmap(node(i)); }
};

// Hermite data per node: kOutputs blocks of 8 derivative terms (term index dx*4 + dy*2 + dz,
// derivatives with respect to the node index, i.e. scaled by the cell widths). Output-major, so
// that one output's 8 terms at a node are one contiguous run (two 4-wide vectors).
inline constexpr int kDerivs = 8;
inline constexpr int kNodeStride = kDerivs * kOutputs;

struct TableData {
  TableSpec spec;
  BuildStats stats;
  double theta_rad = 0;

  // Covered domain. Scene: u* in [lo_s, lo_s q] for each suction's lo_s = u_c rmin / gamma,
  // r in [1, u*/lo_s]; q = rmax/rmin. Blanket: r in [1, r_max], u* in [0, ustar_max].
  std::vector<double> ustar_lo;  // sorted ascending (scene)
  double ratio = 1;              // q
  double ustar_min = 0, ustar_max = 0, r_max = 1;

  Axis ax_r, ax_u;  // x = map(r), y = map(u*)
  int ns = 2;       // s nodes, uniform in [0, 1]

  // Node data (serialised): column flags and log d*_rupt per (i, j); values per (i, j, k).
  std::vector<std::uint8_t> column_built;  // nr * nu
  std::vector<double> log_rupture;         // nr * nu
  std::vector<NodeValues> values;          // nr * nu * ns

  // Derived (recomputed by finalize()).
  // Blanket tables interpolate log F*, log V* (V* spans decades up to u*max); scene tables F*
  // and V* themselves (narrow ranges: as accurate, and the lookup saves two exp calls).
  bool log_fv = false;
  double inv_hx = 1, inv_hy = 1, inv_hs = 1;  // inverse cell widths: no division in the lookup
  std::vector<std::uint8_t> cell_built;        // (nr - 1) * (nu - 1)
  std::vector<std::array<double, 4>> rupt_herm; // per column: f, fx, fy, fxy of 1/d*_rupt
  std::vector<double> herm;                     // per node: kNodeStride doubles, [o][d]

  std::size_t col(int i, int j) const { return static_cast<std::size_t>(i) * ax_u.n + j; }
  std::size_t node(int i, int j, int k) const { return col(i, j) * ns + k; }
};

// Computes cell_built, rupt_herm and herm from the node data. Deterministic.
void finalize(TableData& t);

// Relative tolerance of the domain boundaries (points computed as R2/R1 land on them).
inline constexpr double kDomainTol = 1e-9;

// True if (r, u*) is in the covered domain expanded by the relative tolerance `tol`.
// Inline: it is on the lookup's hot path.
inline bool domain_contains(const TableData& t, double r, double u, double tol) noexcept {
  // Written as positive checks so that NaN fails every one of them.
  if (!(r >= 1 - tol)) return false;
  if (t.spec.blanket) return r <= t.r_max * (1 + tol) && u >= 0 && u <= t.ustar_max * (1 + tol);
  for (double lo : t.ustar_lo)
    if (u >= lo * (1 - tol) && u <= lo * t.ratio * (1 + tol) && r * lo <= u * (1 + tol)) return true;
  return false;
}
// True if grid cell (i, j) intersects the domain expanded by `tol` (in mapped coordinates).
bool cell_intersects_domain(const TableData& t, int i, int j, double tol) noexcept;

// Interpolation at mapped coordinates without the domain check; the cell must be built.
// Returns false if (x, y) is in no built cell. out receives the outputs at s.
bool eval_rupture(const TableData& t, double x, double y, double* dstar_rupture) noexcept;
bool eval_outputs(const TableData& t, double x, double y, double s, NodeValues& out) noexcept;

// The lookup's fused path: rupture distance and, if dstar <= d*_rupt, the outputs at dstar
// (dstar < 0 taken as 0). Returns -1 if (x, y) is in no built cell, 0 beyond rupture, 1 if out
// holds the outputs. *dstar_rupture is set unless -1.
int eval_at_distance(const TableData& t, double x, double y, double dstar, double* dstar_rupture,
                     NodeValues& out) noexcept;

// The quantity interpolated for output o from a stored node value (log F*, log V* are stored).
inline double interpolated_of_stored(const TableData& t, int o, double v) noexcept {
  return (!t.log_fv && (o == kLogF || o == kLogV)) ? std::exp(v) : v;
}
// F* or V* from the interpolated quantity.
inline double fv_of_interpolated(const TableData& t, double v) noexcept {
  return t.log_fv ? std::exp(v) : v;
}

// Full values from interpolated outputs (S* = 2 pi_rr + pi_zz).
BridgeValues to_values(const TableData& t, const NodeValues& o, double dstar_rupture) noexcept;

}  // namespace pendular::tables::detail
