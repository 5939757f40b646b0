// Hermite data (finalize) and tensor-product cubic Hermite evaluation.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "tables/table_data.h"

namespace pendular::tables::detail {
namespace {

// Derivatives (per unit index spacing) of the cubic spline through f[0..m-1] with end slopes
// from the cubic through the first / last four points (fourth order, like not-a-knot).
// m = 1: 0; m = 2: the chord; m = 3: the parabola.
void spline_slopes(const double* f, int m, double* d) {
  if (m == 1) {
    d[0] = 0;
    return;
  }
  if (m == 2) {
    d[0] = d[1] = f[1] - f[0];
    return;
  }
  if (m == 3) {
    d[0] = (-3 * f[0] + 4 * f[1] - f[2]) / 2;
    d[1] = (f[2] - f[0]) / 2;
    d[2] = (f[0] - 4 * f[1] + 3 * f[2]) / 2;
    return;
  }
  d[0] = (-11 * f[0] + 18 * f[1] - 9 * f[2] + 2 * f[3]) / 6;
  d[m - 1] = (11 * f[m - 1] - 18 * f[m - 2] + 9 * f[m - 3] - 2 * f[m - 4]) / 6;
  // Interior: d[i-1] + 4 d[i] + d[i+1] = 3 (f[i+1] - f[i-1]); Thomas algorithm.
  const int n = m - 2;
  std::vector<double> c(static_cast<std::size_t>(n)), rhs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) rhs[i] = 3 * (f[i + 2] - f[i]);
  rhs[0] -= d[0];
  rhs[n - 1] -= d[m - 1];
  double beta = 4;
  c[0] = 1 / beta;
  rhs[0] /= beta;
  for (int i = 1; i < n; ++i) {
    beta = 4 - c[i - 1];
    c[i] = 1 / beta;
    rhs[i] = (rhs[i] - rhs[i - 1]) / beta;
  }
  for (int i = n - 2; i >= 0; --i) rhs[i] -= c[i] * rhs[i + 1];
  for (int i = 0; i < n; ++i) d[i + 1] = rhs[i];
}

// Applies spline_slopes along every maximal run of built entries of a line.
// get(i) / set(i, v) address the line; built(i) tells whether entry i exists.
template <class Get, class Set, class Built>
void slopes_along(int n, Get get, Set set, Built built) {
  std::vector<double> f(static_cast<std::size_t>(n)), d(static_cast<std::size_t>(n));
  int i = 0;
  while (i < n) {
    if (!built(i)) {
      ++i;
      continue;
    }
    int e = i;
    while (e < n && built(e)) ++e;
    const int m = e - i;
    for (int q = 0; q < m; ++q) f[q] = get(i + q);
    spline_slopes(f.data(), m, d.data());
    for (int q = 0; q < m; ++q) set(i + q, d[q]);
    i = e;
  }
}

// Cubic Hermite basis on t in [0, 1]: b[corner][derivative]. Written for a short dependent chain;
// exactly (1, 0, 0, 0) at t = 0 and (0, 0, 1, 0) at t = 1, and b[0][0] + b[1][0] = 1.
struct Basis {
  double b[2][2];
  Basis() = default;
  [[gnu::always_inline]] explicit Basis(double t) {
    const double t2 = t * t, tm = t - 1;
    b[1][0] = t2 * (3 - 2 * t);
    b[0][0] = 1 - b[1][0];
    b[0][1] = (t * tm) * tm;
    b[1][1] = t2 * tm;
  }
};

// Cell index and local coordinate of grid coordinate g (clamped to [0, n - 1]).
[[gnu::always_inline]] inline int locate(double g, int n, double& t) {
  // Clamp first, then truncate (u >= 0): no floor call, and NaN-free for finite input.
  const double u = std::clamp(g, 0.0, n - 1.0);
  const int i = std::min(static_cast<int>(u), n - 2);
  t = u - i;  // <= 1 exactly, since u <= n - 1
  return i;
}

// find_cell's slow path, for a located cell (i, j) that is not built: a point on a cell edge
// (within 1e-9 of the cell width, since node coordinates carry rounding) also belongs to the
// neighbour across that edge; the interpolant is continuous, so both agree. False if none is built.
[[gnu::noinline]] bool edge_neighbour(const TableData& t, int& i, int& j, double& tx, double& ty) {
  const int nr1 = t.ax_r.n - 1, nu1 = t.ax_u.n - 1;
  constexpr double kEdge = 1e-9;
  const int di[3] = {0, tx < kEdge ? -1 : 0, tx > 1 - kEdge ? 1 : 0};
  const int dj[3] = {0, ty < kEdge ? -1 : 0, ty > 1 - kEdge ? 1 : 0};
  for (int a : di)
    for (int b : dj) {
      const int ii = i + a, jj = j + b;
      if ((a == 0 && b == 0) || ii < 0 || jj < 0 || ii >= nr1 || jj >= nu1) continue;
      if (!t.cell_built[static_cast<std::size_t>(ii) * nu1 + jj]) continue;
      if (a) tx = a < 0 ? 1.0 : 0.0;
      if (b) ty = b < 0 ? 1.0 : 0.0;
      i = ii;
      j = jj;
      return true;
    }
  return false;
}

// The built cell containing grid point (gx, gy) (clamped), and the local coordinates in it.
// Returns the cell's class (kCellAdmissible, kCellMixed, kCellMasked), or kCellNone if no built
// cell contains the point.
[[gnu::always_inline]] inline std::uint8_t find_cell(const TableData& t, double gx, double gy, int& i,
                                                     int& j, double& tx, double& ty) {
  i = locate(gx, t.ax_r.n, tx);
  j = locate(gy, t.ax_u.n, ty);
  const std::uint8_t cls = t.cell_built[static_cast<std::size_t>(i) * (t.ax_u.n - 1) + j];
  if (cls != kCellNone) [[likely]]
    return cls;
  if (!edge_neighbour(t, i, j, tx, ty)) return kCellNone;
  return t.cell_built[static_cast<std::size_t>(i) * (t.ax_u.n - 1) + j];
}

// The 8 corners of an (x, y, s) cell and the Hermite bases of the point in it. Corner (a, b)
// (a along r, b along u*) of the (r, u*) cell has its two s-corners (c = 0, 1) adjacent in
// memory: h[a*2+b] and h[a*2+b] + kNodeStride. The weight of term d = dx*4 + dy*2 + dz at
// corner (a, b, c) is bx[a][dx] * by[b][dy] * bz[c][dz].
struct Corners {
  const double* h[4];
  Basis bx, by, bz;
};

// Cell of (gx, gy), its bases and the four column indices (a*2+b order). Returns the cell's
// class, kCellNone (0) if no cell.
[[gnu::always_inline]] inline std::uint8_t cell_xy(const TableData& t, double gx, double gy, Corners& c,
                                                   std::size_t cols[4]) {
  double tx, ty;
  int i, j;
  const std::uint8_t cls = find_cell(t, gx, gy, i, j, tx, ty);
  if (cls == kCellNone) return kCellNone;
  c.bx = Basis(tx);
  c.by = Basis(ty);
  const std::size_t c00 = t.col(i, j), nu = static_cast<std::size_t>(t.ax_u.n);
  cols[0] = c00;
  cols[1] = c00 + 1;
  cols[2] = c00 + nu;
  cols[3] = c00 + nu + 1;
  return cls;
}

// The s-cell of s in [0, 1] and the corner pointers.
[[gnu::always_inline]] inline void cell_s(const TableData& t, double s, const std::size_t cols[4],
                                          Corners& c) {
  const double u = s * t.inv_hs;  // in [0, ns - 1]
  const int k = std::min(static_cast<int>(u), t.ns - 2);
  c.bz = Basis(u - k);
  for (int ab = 0; ab < 4; ++ab)
    c.h[ab] = &t.herm[(cols[ab] * t.ns + static_cast<std::size_t>(k)) * kNodeStride];
}

// The interpolated 1/d*_rupt in the cell (bicubic of g, then g^4 or exp(-g)). Scalar, and the
// project compiles without FP contraction, so the value is the same in every kernel.
[[gnu::always_inline]] inline double inv_rupture(const TableData& t, const std::size_t cols[4],
                                                 const Corners& c) {
  double part[4];
  for (int ab = 0; ab < 4; ++ab) {
    const auto& h = t.rupt_herm[cols[ab]];
    const double* X = c.bx.b[ab >> 1];
    const double* Y = c.by.b[ab & 1];
    part[ab] = X[0] * (Y[0] * h[0] + Y[1] * h[2]) + X[1] * (Y[0] * h[1] + Y[1] * h[3]);
  }
  const double g = (part[0] + part[1]) + (part[2] + part[3]);
  if (t.rupt_root4) [[likely]] {
    const double g2 = g * g;
    return g2 * g2;
  }
  return std::exp(-g);
}

// The lookup's dependent chain: cell -> d*_rupt -> s -> s-cell. Returns -1 if (gx, gy) is in no
// built cell, 0 beyond rupture, else the cell's class (kCellAdmissible, kCellMixed, kCellMasked)
// with c set. *dr is set unless -1. The rupture test compares with the returned d*_rupt itself,
// so lookup(rupture_distance()) is a bridge where delta1 is admissible there.
[[gnu::always_inline]] inline int front(const TableData& t, double gx, double gy, double dstar,
                                        Corners& c, double* dr) {
  std::size_t cols[4];
  const std::uint8_t cls = cell_xy(t, gx, gy, c, cols);
  if (cls == kCellNone) return -1;
  const double inv_dr = inv_rupture(t, cols, c);
  *dr = 1.0 / inv_dr;  // off the chain to s
  if (dstar > *dr) return 0;
  cell_s(t, std::sqrt(std::max(0.0, 1.0 - std::max(dstar, 0.0) * inv_dr)), cols, c);
  return cls;
}

static_assert(kOutputs == 6 && kDerivs == 8, "the kernels below are written for 6 x 8 terms");

// Portable kernels (2-wide vectors: SSE2 on x86-64 without any -march flag). The weights are
// built in registers from the bases (storing scalars and reloading them as vectors would stall
// store-to-load forwarding).
typedef double v2 __attribute__((vector_size(16)));

[[gnu::always_inline]] inline void sum6_generic(const Corners& c, double* out) {
  v2 acc[kOutputs] = {};
  for (int ab = 0; ab < 4; ++ab) {
    const double* X = c.bx.b[ab >> 1];
    const double* Y = c.by.b[ab & 1];
    const double xy[4] = {X[0] * Y[0], X[0] * Y[1], X[1] * Y[0], X[1] * Y[1]};
    for (int k = 0; k < 2; ++k) {
      const v2 z = {c.bz.b[k][0], c.bz.b[k][1]};
      v2 w[4];
      for (int q = 0; q < 4; ++q) w[q] = xy[q] * z;
      const double* p = c.h[ab] + k * kNodeStride;
      for (int o = 0; o < kOutputs; ++o) {
        v2 hv[4];
        std::memcpy(hv, p + o * kDerivs, sizeof hv);
        acc[o] += (w[0] * hv[0] + w[1] * hv[1]) + (w[2] * hv[2] + w[3] * hv[3]);
      }
    }
  }
  for (int o = 0; o < kOutputs; ++o) out[o] = acc[o][0] + acc[o][1];
}

[[gnu::always_inline]] inline double sum1_generic(const Corners& c, int o) {
  v2 acc0 = {}, acc1 = {};
  for (int ab = 0; ab < 4; ++ab) {
    const double* X = c.bx.b[ab >> 1];
    const double* Y = c.by.b[ab & 1];
    const double xy[4] = {X[0] * Y[0], X[0] * Y[1], X[1] * Y[0], X[1] * Y[1]};
    for (int k = 0; k < 2; ++k) {
      const v2 z = {c.bz.b[k][0], c.bz.b[k][1]};
      v2 hv[4];
      std::memcpy(hv, c.h[ab] + k * kNodeStride + o * kDerivs, sizeof hv);
      acc0 += (xy[0] * z) * hv[0] + (xy[1] * z) * hv[1];
      acc1 += (xy[2] * z) * hv[2] + (xy[3] * z) * hv[3];
    }
  }
  const v2 a = acc0 + acc1;
  return a[0] + a[1];
}

#if defined(__x86_64__) && defined(__GNUC__)
#define PENDULAR_AVX2 __attribute__((target("avx2,fma")))

// AVX2 + FMA kernels, compiled for these functions only (no global -march flag) and chosen at
// run time on CPUs that have both. Term vectors: d = 0..3 (dx = 0) and d = 4..7 (dx = 1), each
// (dy, dz) = (0,0), (0,1), (1,0), (1,1); weights bx[a][dx] * (by[b][dy] * bz[c][dz]). Per
// corner and output two independent fused multiply-adds: 12 chains of 8 for the 6 outputs.
PENDULAR_AVX2 [[gnu::always_inline]] inline void yz_vectors(const Corners& c, __m256d yz[2][2]) {
  for (int b = 0; b < 2; ++b) {
    const __m256d y = _mm256_setr_pd(c.by.b[b][0], c.by.b[b][0], c.by.b[b][1], c.by.b[b][1]);
    for (int k = 0; k < 2; ++k)
      yz[b][k] = _mm256_mul_pd(
          y, _mm256_setr_pd(c.bz.b[k][0], c.bz.b[k][1], c.bz.b[k][0], c.bz.b[k][1]));
  }
}

PENDULAR_AVX2 [[gnu::always_inline]] inline void sum6_avx2(const Corners& c, double* out) {
  __m256d yz[2][2];
  yz_vectors(c, yz);
  __m256d lo[kOutputs], hi[kOutputs];
  for (int o = 0; o < kOutputs; ++o) lo[o] = hi[o] = _mm256_setzero_pd();
  for (int ab = 0; ab < 4; ++ab)
    for (int k = 0; k < 2; ++k) {
      const __m256d w0 = _mm256_mul_pd(_mm256_set1_pd(c.bx.b[ab >> 1][0]), yz[ab & 1][k]);
      const __m256d w1 = _mm256_mul_pd(_mm256_set1_pd(c.bx.b[ab >> 1][1]), yz[ab & 1][k]);
      const double* p = c.h[ab] + k * kNodeStride;
      for (int o = 0; o < kOutputs; ++o) {
        lo[o] = _mm256_fmadd_pd(w0, _mm256_load_pd(p + o * kDerivs), lo[o]);
        hi[o] = _mm256_fmadd_pd(w1, _mm256_load_pd(p + o * kDerivs + 4), hi[o]);
      }
    }
  // Horizontal sums, two outputs per step.
  for (int o = 0; o < kOutputs; o += 2) {
    const __m256d hs =
        _mm256_hadd_pd(_mm256_add_pd(lo[o], hi[o]), _mm256_add_pd(lo[o + 1], hi[o + 1]));
    _mm_storeu_pd(out + o, _mm_add_pd(_mm256_castpd256_pd128(hs), _mm256_extractf128_pd(hs, 1)));
  }
}

PENDULAR_AVX2 [[gnu::always_inline]] inline double sum1_avx2(const Corners& c, int o) {
  __m256d yz[2][2];
  yz_vectors(c, yz);
  __m256d acc[2][2];
  for (auto& a : acc) a[0] = a[1] = _mm256_setzero_pd();
  for (int ab = 0; ab < 4; ++ab)
    for (int k = 0; k < 2; ++k) {
      const __m256d w0 = _mm256_mul_pd(_mm256_set1_pd(c.bx.b[ab >> 1][0]), yz[ab & 1][k]);
      const __m256d w1 = _mm256_mul_pd(_mm256_set1_pd(c.bx.b[ab >> 1][1]), yz[ab & 1][k]);
      const double* p = c.h[ab] + k * kNodeStride + o * kDerivs;
      acc[k][0] = _mm256_fmadd_pd(w0, _mm256_load_pd(p), acc[k][0]);
      acc[k][1] = _mm256_fmadd_pd(w1, _mm256_load_pd(p + 4), acc[k][1]);
    }
  const __m256d a =
      _mm256_add_pd(_mm256_add_pd(acc[0][0], acc[0][1]), _mm256_add_pd(acc[1][0], acc[1][1]));
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
}
const bool kUseAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
constexpr bool kUseAvx2 = false;
#endif

// Whole lookups per kernel (everything inlined into one function each).
inline BridgeValues no_bridge(const TableData& t, double dr, LookupStatus why) noexcept {
  BridgeValues v;
  v.status = why;
  v.dstar_rupture = dr;
  v.error_bound = t.stats.max_rel_err;
  return v;
}

BridgeValues to_values_of(const TableData& t, const double* o, double dstar_rupture) noexcept;

// Admissibility: a masked cell answers no_admissible_bridge; in a mixed cell the interpolated
// delta1 decides, computed by SUM1 in both lookups so that they agree on the status bit for bit.
#define PENDULAR_LOOKUP_BODY(SUM6, SUM1)                                               \
  BridgeValues v;                                                                      \
  if (!domain_contains(t, r, ustar, kDomainTol) || std::isnan(dstar)) return v;        \
  Corners c;                                                                           \
  double dr = 0;                                                                       \
  const int st = front(t, t.ax_r.grid(r), t.ax_u.grid(ustar), dstar, c, &dr);          \
  if (st < 0) return v;                                                                \
  if (st == 0) return no_bridge(t, dr, LookupStatus::no_bridge);                       \
  if (st != kCellAdmissible) [[unlikely]] {                                            \
    if (st == kCellMasked || !(SUM1(c, kDelta1) <= t.delta1_max))                      \
      return no_bridge(t, dr, LookupStatus::no_admissible_bridge);                     \
  }                                                                                    \
  double o[kOutputs];                                                                  \
  SUM6(c, o);                                                                          \
  return to_values_of(t, o, dr);

#define PENDULAR_FORCE_BODY(SUM1)                                                      \
  BridgeTable::Force f;                                                                \
  if (!domain_contains(t, r, ustar, kDomainTol) || std::isnan(dstar)) return f;        \
  Corners c;                                                                           \
  const int st = front(t, t.ax_r.grid(r), t.ax_u.grid(ustar), dstar, c, &f.dstar_rupture);  \
  if (st < 0) return f;                                                                \
  if (st == 0) {                                                                       \
    f.status = LookupStatus::no_bridge;                                                \
    return f;                                                                          \
  }                                                                                    \
  if (st != kCellAdmissible) [[unlikely]] {                                            \
    if (st == kCellMasked || !(SUM1(c, kDelta1) <= t.delta1_max)) {                    \
      f.status = LookupStatus::no_admissible_bridge;                                   \
      return f;                                                                        \
    }                                                                                  \
  }                                                                                    \
  f.status = LookupStatus::bridge;                                                     \
  f.fstar = fv_of_interpolated(t, SUM1(c, kF));                                        \
  return f;

BridgeValues lookup_generic(const TableData& t, double r, double ustar, double dstar) noexcept {
  PENDULAR_LOOKUP_BODY(sum6_generic, sum1_generic)
}
BridgeTable::Force force_generic(const TableData& t, double r, double ustar,
                                 double dstar) noexcept {
  PENDULAR_FORCE_BODY(sum1_generic)
}
// rupture_at per kernel: the same compiled front as the lookup, so bit-identical d*_rupt.
bool rupture_generic(const TableData& t, double r, double ustar, double* dr) noexcept {
  Corners c;
  return front(t, t.ax_r.grid(r), t.ax_u.grid(ustar), 0.0, c, dr) >= 0;
}
#if defined(__x86_64__) && defined(__GNUC__)
PENDULAR_AVX2 bool rupture_avx2(const TableData& t, double r, double ustar, double* dr) noexcept {
  Corners c;
  return front(t, t.ax_r.grid(r), t.ax_u.grid(ustar), 0.0, c, dr) >= 0;
}
PENDULAR_AVX2 BridgeValues lookup_avx2(const TableData& t, double r, double ustar,
                                       double dstar) noexcept {
  PENDULAR_LOOKUP_BODY(sum6_avx2, sum1_avx2)
}
PENDULAR_AVX2 BridgeTable::Force force_avx2(const TableData& t, double r, double ustar,
                                            double dstar) noexcept {
  PENDULAR_FORCE_BODY(sum1_avx2)
}
#endif

#undef PENDULAR_LOOKUP_BODY
#undef PENDULAR_FORCE_BODY

#if defined(__x86_64__) && defined(__GNUC__)
PENDULAR_AVX2 void sum6_avx2_call(const Corners& c, double* out) { sum6_avx2(c, out); }
#endif

// The corner sum through the run-time chosen kernel (for eval_outputs).
void sum6(const Corners& c, double* out) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (kUseAvx2) return sum6_avx2_call(c, out);
#endif
  sum6_generic(c, out);
}

BridgeValues to_values_of(const TableData& t, const double* o, double dstar_rupture) noexcept {
  BridgeValues v;
  v.status = LookupStatus::bridge;
  v.exists = true;
  v.fstar = fv_of_interpolated(t, o[kF]);
  v.vstar = fv_of_interpolated(t, o[kV]);
  v.delta1_rad = o[kDelta1];
  v.delta2_rad = o[kDelta2];
  v.pi_rr = o[kPiRR];
  v.pi_zz = o[kPiZZ];
  v.sstar = 2 * v.pi_rr + v.pi_zz;
  v.dstar_rupture = dstar_rupture;
  v.error_bound = t.stats.max_rel_err;
  return v;
}

// The admissibility class of every built (r, u*) cell (see TableData::cell_built): the tricubic
// Hermite interpolant of delta1 on each (r, u*, s) cell is rewritten in Bernstein form (per
// direction, values and derivatives f0, d0, f1, d1 give the control points f0, f0 + d0/3,
// f1 - d1/3, f1), and the interpolant lies between the smallest and the largest of its 64 control
// points. A margin of 1e-12 rad covers the rounding of the evaluated interpolant.
void classify_cells(TableData& t) {
  const int nr = t.ax_r.n, nu = t.ax_u.n, ns = t.ns;
  constexpr double kMargin = 1e-12;
  constexpr double M[4][4] = {{1, 0, 0, 0}, {1, 1.0 / 3, 0, 0}, {0, 0, 1, -1.0 / 3}, {0, 0, 1, 0}};
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nu; ++j) {
      std::uint8_t& cls = t.cell_built[static_cast<std::size_t>(i) * (nu - 1) + j];
      if (cls == kCellNone) continue;
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k + 1 < ns; ++k) {
        // h[qa][qb][qc]: per direction q = 0 value at 0, 1 derivative at 0, 2 value at 1, 3
        // derivative at 1.
        double h[4][4][4], b1[4][4][4], b2[4][4][4];
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) {
              const double* p = &t.herm[t.node(i + a, j + b, k + c) * kNodeStride +
                                        static_cast<std::size_t>(kDelta1) * kDerivs];
              for (int dx = 0; dx < 2; ++dx)
                for (int dy = 0; dy < 2; ++dy)
                  for (int dz = 0; dz < 2; ++dz) h[2 * a + dx][2 * b + dy][2 * c + dz] = p[dx * 4 + dy * 2 + dz];
            }
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y)
            for (int z = 0; z < 4; ++z) {
              double v = 0;
              for (int q = 0; q < 4; ++q) v += M[x][q] * h[q][y][z];
              b1[x][y][z] = v;
            }
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y)
            for (int z = 0; z < 4; ++z) {
              double v = 0;
              for (int q = 0; q < 4; ++q) v += M[y][q] * b1[x][q][z];
              b2[x][y][z] = v;
            }
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y)
            for (int z = 0; z < 4; ++z) {
              double v = 0;
              for (int q = 0; q < 4; ++q) v += M[z][q] * b2[x][y][q];
              lo = std::min(lo, v);
              hi = std::max(hi, v);
            }
      }
      cls = hi <= t.delta1_max - kMargin ? kCellAdmissible
            : lo > t.delta1_max + kMargin ? kCellMasked
                                          : kCellMixed;
    }
}

}  // namespace

void finalize(TableData& t) {
  const int nr = t.ax_r.n, nu = t.ax_u.n, ns = t.ns;
  t.ax_r.prepare();
  t.ax_u.prepare();
  t.inv_hs = ns - 1.0;
  t.log_fv = t.spec.blanket;
  t.rupt_root4 = !t.spec.blanket;
  t.delta1_max = std::numbers::pi / 2 - t.theta_rad;
  t.cell_built.assign(static_cast<std::size_t>(nr - 1) * (nu - 1), kCellNone);
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nu; ++j)
      t.cell_built[static_cast<std::size_t>(i) * (nu - 1) + j] =
          t.column_built[t.col(i, j)] && t.column_built[t.col(i + 1, j)] &&
                  t.column_built[t.col(i, j + 1)] && t.column_built[t.col(i + 1, j + 1)]
              ? kCellAdmissible
              : kCellNone;  // classified below, once the Hermite data exists

  auto cb = [&](int i, int j) { return t.column_built[t.col(i, j)] != 0; };
  // g(d*_rupt): f, fx, fy, fxy (fxy = D_y of fx). g = d*_rupt^(-1/4) (scene) is nearly as
  // smooth as log d*_rupt and 1/d*_rupt = g^4 needs no exp in the lookup. (Interpolating
  // 1/d*_rupt itself needs 2.4x the nodes for the paper's scene at 1e-4: measured.)
  const std::size_t ncol = static_cast<std::size_t>(nr) * nu;
  t.rupt_herm.assign(ncol, {0, 0, 0, 0});
  for (std::size_t c = 0; c < ncol; ++c)
    t.rupt_herm[c][0] = t.rupt_root4 ? std::exp(-0.25 * t.log_rupture[c]) : t.log_rupture[c];
  for (int j = 0; j < nu; ++j)
    slopes_along(
        nr, [&](int i) { return t.rupt_herm[t.col(i, j)][0]; },
        [&](int i, double v) { t.rupt_herm[t.col(i, j)][1] = v; }, [&](int i) { return cb(i, j); });
  for (int i = 0; i < nr; ++i) {
    slopes_along(
        nu, [&](int j) { return t.rupt_herm[t.col(i, j)][0]; },
        [&](int j, double v) { t.rupt_herm[t.col(i, j)][2] = v; }, [&](int j) { return cb(i, j); });
    slopes_along(
        nu, [&](int j) { return t.rupt_herm[t.col(i, j)][1]; },
        [&](int j, double v) { t.rupt_herm[t.col(i, j)][3] = v; }, [&](int j) { return cb(i, j); });
  }

  // Node outputs: derivative index dx*4 + dy*2 + dz. Order: f; fz; fx, fxz; fy, fyz, fxy, fxyz.
  t.herm.assign(static_cast<std::size_t>(nr) * nu * ns * kNodeStride, 0.0);
  auto H = [&](int i, int j, int k, int d, int o) -> double& {
    return t.herm[t.node(i, j, k) * kNodeStride + static_cast<std::size_t>(o) * kDerivs + d];
  };
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nu; ++j)
      if (cb(i, j))
        for (int k = 0; k < ns; ++k)
          for (int o = 0; o < kOutputs; ++o)
            H(i, j, k, 0, o) = t.values[t.node(i, j, k)][o];
  auto along_z = [&](int from, int to) {
    for (int i = 0; i < nr; ++i)
      for (int j = 0; j < nu; ++j)
        if (cb(i, j))
          for (int o = 0; o < kOutputs; ++o)
            slopes_along(
                ns, [&](int k) { return H(i, j, k, from, o); },
                [&](int k, double v) { H(i, j, k, to, o) = v; }, [](int) { return true; });
  };
  auto along_x = [&](int from, int to) {
    for (int j = 0; j < nu; ++j)
      for (int k = 0; k < ns; ++k)
        for (int o = 0; o < kOutputs; ++o)
          slopes_along(
              nr, [&](int i) { return H(i, j, k, from, o); },
              [&](int i, double v) { H(i, j, k, to, o) = v; }, [&](int i) { return cb(i, j); });
  };
  auto along_y = [&](int from, int to) {
    for (int i = 0; i < nr; ++i)
      for (int k = 0; k < ns; ++k)
        for (int o = 0; o < kOutputs; ++o)
          slopes_along(
              nu, [&](int j) { return H(i, j, k, from, o); },
              [&](int j, double v) { H(i, j, k, to, o) = v; }, [&](int j) { return cb(i, j); });
  };
  along_x(0, 4);  // fx
  along_y(0, 2);  // fy
  along_y(4, 6);  // fxy
  along_z(0, 1);  // fz
  along_z(4, 5);  // fxz
  along_z(2, 3);  // fyz
  along_z(6, 7);  // fxyz
  classify_cells(t);
}

// Mapped coordinates -> grid coordinates (validation and tests use mapped coordinates).
bool eval_rupture(const TableData& t, double x, double y, double* dstar_rupture) noexcept {
  Corners c;
  std::size_t cols[4];
  if (!cell_xy(t, (x - t.ax_r.lo) * t.ax_r.inv_h, (y - t.ax_u.lo) * t.ax_u.inv_h, c, cols))
    return false;
  *dstar_rupture = 1.0 / inv_rupture(t, cols, c);
  return true;
}

bool eval_outputs(const TableData& t, double x, double y, double s, NodeValues& out) noexcept {
  Corners c;
  std::size_t cols[4];
  if (!cell_xy(t, (x - t.ax_r.lo) * t.ax_r.inv_h, (y - t.ax_u.lo) * t.ax_u.inv_h, c, cols))
    return false;
  cell_s(t, std::clamp(s, 0.0, 1.0), cols, c);
  sum6(c, out.data());
  return true;
}

bool rupture_at(const TableData& t, double r, double ustar, double* dstar_rupture) noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  if (kUseAvx2) return rupture_avx2(t, r, ustar, dstar_rupture);
#endif
  return rupture_generic(t, r, ustar, dstar_rupture);
}

BridgeValues to_values(const TableData& t, const NodeValues& o, double dstar_rupture) noexcept {
  return to_values_of(t, o.data(), dstar_rupture);
}

BridgeValues lookup_portable(const TableData& t, double r, double ustar, double dstar) noexcept {
  return lookup_generic(t, r, ustar, dstar);
}
bool lookup_uses_avx2() noexcept { return kUseAvx2; }

}  // namespace pendular::tables::detail

namespace pendular::tables {

// The hot paths, in the same translation unit as the kernels so that everything inlines.
BridgeValues BridgeTable::lookup(double r, double ustar, double dstar) const noexcept {
  const detail::TableData* t = data_.get();
  if (!t) return {};
#if defined(__x86_64__) && defined(__GNUC__)
  if (detail::kUseAvx2) return detail::lookup_avx2(*t, r, ustar, dstar);
#endif
  return detail::lookup_generic(*t, r, ustar, dstar);
}

BridgeTable::Force BridgeTable::lookup_force(double r, double ustar, double dstar) const noexcept {
  const detail::TableData* t = data_.get();
  if (!t) return {};
#if defined(__x86_64__) && defined(__GNUC__)
  if (detail::kUseAvx2) return detail::force_avx2(*t, r, ustar, dstar);
#endif
  return detail::force_generic(*t, r, ustar, dstar);
}

}  // namespace pendular::tables
