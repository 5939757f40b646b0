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

// Hermite data per node: 8 derivative combinations (index dx*4 + dy*2 + dz, derivatives with
// respect to the node index, i.e. scaled by the cell widths) times kOutputs.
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
  double inv_hx = 1, inv_hy = 1, inv_hs = 1;  // inverse cell widths: no division in the lookup
  std::vector<std::uint8_t> cell_built;        // (nr - 1) * (nu - 1)
  std::vector<std::array<double, 4>> rupt_herm; // per column: f, fx, fy, fxy
  std::vector<double> herm;                     // per node: kNodeStride doubles

  std::size_t col(int i, int j) const { return static_cast<std::size_t>(i) * ax_u.n + j; }
  std::size_t node(int i, int j, int k) const { return col(i, j) * ns + k; }
};

// Computes cell_built, rupt_herm and herm from the node data. Deterministic.
void finalize(TableData& t);

// True if (r, u*) is in the covered domain expanded by the relative tolerance `tol`.
bool domain_contains(const TableData& t, double r, double ustar, double tol) noexcept;
// True if grid cell (i, j) intersects the domain expanded by `tol` (in mapped coordinates).
bool cell_intersects_domain(const TableData& t, int i, int j, double tol) noexcept;

// Interpolation at mapped coordinates without the domain check; the cell must be built.
// Returns false if (x, y) is in no built cell. out receives the outputs at s.
bool eval_rupture(const TableData& t, double x, double y, double* log_rupt) noexcept;
bool eval_outputs(const TableData& t, double x, double y, double s, NodeValues& out) noexcept;

// The lookup's fused path: rupture distance and, if dstar <= d*_rupt, the outputs at dstar
// (dstar < 0 taken as 0). Returns -1 if (x, y) is in no built cell, 0 beyond rupture, 1 if out
// holds the outputs. *dstar_rupture is set unless -1.
int eval_at_distance(const TableData& t, double x, double y, double dstar, double* dstar_rupture,
                     NodeValues& out) noexcept;

// Full values from interpolated outputs (exp of logs, S* = 2 pi_rr + pi_zz).
BridgeValues to_values(const NodeValues& o, double dstar_rupture, double error_bound) noexcept;

}  // namespace pendular::tables::detail
