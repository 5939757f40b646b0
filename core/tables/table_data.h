// Internal representation of a BridgeTable (core/tables only): grid axes, domain, node values
// and the derived Hermite data the lookup evaluates.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "tables/bridge_table.h"
#include "tables/column.h"

namespace pendular::tables::detail {

// Natural log for finite v > 0 (normal numbers), inline and branch-free: v = 2^k m with m in
// [sqrt(1/2), sqrt(2)); m = c (1 + q) with c the centre of one of 256 subintervals (table of
// 1/c and log c), log m = log c + log1p(q), |q| < 0.0039, by its series to q^6 (truncation
// < 2e-18). Absolute error a few 1e-16 (the same map as std::log to rounding), and fewer
// instructions than a libm call: the lookup is throughput-bound.
struct LogTable {
  double inv_c[256], log_c[256];
  LogTable() {
    for (int i = 0; i < 256; ++i) {
      // Index i = e * 128 + j: m = 2^(e-1) (1 + f), f in [j/128, (j+1)/128).
      const double c = std::ldexp(1 + (i % 128 + 0.5) / 128, i / 128 - 1);
      inv_c[i] = 1 / c;
      log_c[i] = std::log(c);
    }
  }
};
// Defined (and dynamically initialised) once, in a unit with default flags (interpolate.cpp): an
// inline variable's initialiser would be compiled into every unit, the AVX2 one included, and any
// of them may be the one that runs at start-up. Not for use during static initialisation.
extern const LogTable kLogTable;

inline double log_pos(double v) noexcept {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(v);
  const std::uint64_t tmp = b - 0x3fe6a09e667f3bcdull;  // bits of sqrt(1/2)
  const std::int64_t k = static_cast<std::int64_t>(tmp) >> 52;
  const std::uint64_t mb = b - (static_cast<std::uint64_t>(k) << 52);  // m, exponent -1 or 0
  const double m = std::bit_cast<double>(mb);
  const std::size_t i = static_cast<std::size_t>(((mb >> 52) & 1) << 7 | ((mb >> 45) & 127));
  const double q = m * kLogTable.inv_c[i] - 1, q2 = q * q;
  // log1p(q) = q - q^2/2 + q^3/3 - q^4/4 + q^5/5 - q^6/6, evaluated in pairs (short chain).
  const double p = (-0.5 + q * (1.0 / 3)) + q2 * ((-0.25 + q * 0.2) + q2 * (-1.0 / 6));
  const double kd = static_cast<double>(k);
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1, kLn2Lo = 0x1.ef35793c76730p-45;
  return (kd * kLn2Hi + kLogTable.log_c[i]) + (q + (q2 * p + kd * kLn2Lo));
}

// A uniform grid in a mapped coordinate c: c = v (linear) or c = log(v + offset) (log, by log_pos
// at build and lookup alike; offset 0 for r and a scene's u*, 1 for a blanket's u*, which starts
// at 0).
struct Axis {
  bool log_map = false;
  double lo = 0, hi = 1;  // range of c
  int n = 2;              // nodes, >= 2
  double offset = 0;      // log_map only
  double inv_h = 1;       // derived by prepare() (not serialised): no division in the lookup
  double h() const { return (hi - lo) / (n - 1); }
  double map(double v) const { return log_map ? log_pos(v + offset) : v; }
  double unmap(double c) const { return log_map ? (offset == 1 ? std::expm1(c) : std::exp(c) - offset) : c; }
  double node(int i) const { return i == n - 1 ? hi : lo + i * h(); }
  double value(int i) const { return unmap(node(i)); }
  void prepare() { inv_h = 1.0 / h(); }
  // Grid coordinate (map(v) - lo) / h of a value.
  double grid(double v) const { return (map(v) - lo) * inv_h; }
};

// 64-byte aligned storage for the Hermite data: a node's 48 doubles then span whole cache lines
// and no vector load straddles two.
template <class T>
struct AlignedAlloc {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  AlignedAlloc() = default;
  template <class U>
  AlignedAlloc(const AlignedAlloc<U>&) noexcept {}
  T* allocate(std::size_t k) { return static_cast<T*>(::operator new(k * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlign); }
  template <class U>
  bool operator==(const AlignedAlloc<U>&) const noexcept { return true; }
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

  // Node data (serialised): column flags and log d*_rupt per (i, j); values per (i, j, k), the
  // interpolated quantities (see log_fv), continued past delta1 = 90 deg - theta where the branch
  // needs it (column.h).
  std::vector<std::uint8_t> column_built;  // nr * nu
  std::vector<double> log_rupture;         // nr * nu
  std::vector<NodeValues> values;          // nr * nu * ns

  // Derived (recomputed by finalize()).
  // Blanket tables interpolate log F*, log V* (V* spans decades up to u*max); scene tables F*
  // and V* themselves (narrow ranges: as accurate, and the lookup saves two exp calls).
  bool log_fv = false;
  // The admissible end of the branch, 90 deg - theta (radians): a query whose interpolated delta1
  // exceeds it has no admissible bridge (paper Section 2.1).
  double delta1_max = 0;
  // d*_rupt is interpolated as g = d*_rupt^(-1/4) in scene tables (1/d*_rupt = (g^2)^2: two
  // multiplications in the lookup instead of an exp) and as g = log d*_rupt in blanket tables
  // (d*_rupt spans decades there).
  bool rupt_root4 = false;
  double inv_hs = 1;                            // s cells per unit s (no division in the lookup)
  // Per (r, u*) cell, (nr - 1) * (nu - 1): kCellNone (a corner is not built), or, from the
  // Bernstein (Bezier) bound of the interpolated delta1 over the cell's whole (r, u*, s) box,
  // kCellAdmissible (delta1 <= delta1_max everywhere: no test in the lookup), kCellMasked
  // (delta1 > delta1_max everywhere: no admissible bridge) or kCellMixed (the lookup compares the
  // interpolated delta1 with delta1_max).
  std::vector<std::uint8_t> cell_built;
  std::vector<std::array<double, 4>> rupt_herm; // per column: g, gx, gy, gxy (g of d*_rupt)
  std::vector<double, AlignedAlloc<double>> herm;  // per node: kNodeStride doubles, [o][d]

  std::size_t col(int i, int j) const { return static_cast<std::size_t>(i) * ax_u.n + j; }
  std::size_t node(int i, int j, int k) const { return col(i, j) * ns + k; }
};

// Refinement rounds of BridgeTable::build after the pilot grid.
inline constexpr int kMaxRounds = 6;

inline constexpr std::uint8_t kCellNone = 0, kCellAdmissible = 1, kCellMixed = 2, kCellMasked = 3;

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
// The covered domain and the axes' ranges of t.spec (t.ax_r.n, t.ax_u.n as given), a pure function
// of the spec and, for a blanket table, its u*max: the build lays tables out with it, and
// deserialize() checks a blob's stored domain against it.
void set_domain(TableData& t, double blanket_ustar_max);

// True if grid cell (i, j) intersects the domain expanded by `tol` (in mapped coordinates).
bool cell_intersects_domain(const TableData& t, int i, int j, double tol) noexcept;

// Interpolation at mapped coordinates without the domain check; the cell must be built.
// Returns false if (x, y) is in no built cell. out receives the interpolated quantities at s
// (masked or not: compare out[kDelta1] with delta1_max).
bool eval_rupture(const TableData& t, double x, double y, double* dstar_rupture) noexcept;
bool eval_outputs(const TableData& t, double x, double y, double s, NodeValues& out) noexcept;

// lookup() through the portable (SSE2) kernel whatever the CPU, for tests: lookup() itself uses
// the AVX2 + FMA kernel where the CPU has it.
BridgeValues lookup_portable(const TableData& t, double r, double ustar, double dstar) noexcept;
// True if lookup() runs the AVX2 + FMA kernel on this CPU.
bool lookup_uses_avx2() noexcept;

// The interpolated d*_rupt at (r, u*) through the lookup's own code (bit-identical to the
// rupture test of lookup()); false if (r, u*) is in no built cell. No domain check.
bool rupture_at(const TableData& t, double r, double ustar, double* dstar_rupture) noexcept;

// The quantity interpolated (and stored) for output o from a plain column value: log F*, log V*
// in blanket tables, every other value as is. A blanket node needs F*, V* > 0 (checked by the
// build).
inline double interpolated_of_value(bool log_fv, int o, double v) noexcept {
  return (log_fv && (o == kF || o == kV)) ? std::log(v) : v;
}
// F* or V* from the interpolated quantity.
inline double fv_of_interpolated(const TableData& t, double v) noexcept {
  return t.log_fv ? std::exp(v) : v;
}

// Full values from interpolated outputs (S* = 2 pi_rr + pi_zz).
BridgeValues to_values(const TableData& t, const NodeValues& o, double dstar_rupture) noexcept;

}  // namespace pendular::tables::detail
