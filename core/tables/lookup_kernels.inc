// The lookup kernels of a scene bridge table: cell location, the cubic Hermite bases, the
// rupture-distance front and the corner sums, written once. Included by lookup_portable.cpp
// (default flags: 2-wide SSE2 vectors) and lookup_avx2.cpp (-mavx2 -mfma: the AVX2 + FMA sums),
// and by interpolate.cpp for the portable pieces of evaluation. Internal linkage on purpose (as
// core/dem/lanes.h): each unit keeps its own copy, none compiled for a wider set can stand in for
// another's (a test checks the wide unit defines no weak symbol).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "tables/lookup_kernels.h"
#include "tables/table_data.h"

namespace pendular::tables::detail {
namespace {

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

// The interpolated 1/d*_rupt in the cell (bicubic of g, then g^4 or exp(-g)). Scalar; the AVX2 +
// FMA unit contracts its products into FMAs, so each kernel set has its own value (consistent
// within the set: its lookups, rupture distances and force lookups share this one front).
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

#if defined(__AVX2__) && defined(__FMA__)
// AVX2 + FMA kernels, compiled in lookup_avx2.cpp (-mavx2 -mfma) and chosen once per process on
// CPUs that have both (lookup_kernels.h). Term vectors: d = 0..3 (dx = 0) and d = 4..7 (dx = 1), each
// (dy, dz) = (0,0), (0,1), (1,0), (1,1); weights bx[a][dx] * (by[b][dy] * bz[c][dz]). Per
// corner and output two independent fused multiply-adds: 12 chains of 8 for the 6 outputs.
[[gnu::always_inline]] inline void yz_vectors(const Corners& c, __m256d yz[2][2]) {
  for (int b = 0; b < 2; ++b) {
    const __m256d y = _mm256_setr_pd(c.by.b[b][0], c.by.b[b][0], c.by.b[b][1], c.by.b[b][1]);
    for (int k = 0; k < 2; ++k)
      yz[b][k] = _mm256_mul_pd(
          y, _mm256_setr_pd(c.bz.b[k][0], c.bz.b[k][1], c.bz.b[k][0], c.bz.b[k][1]));
  }
}

[[gnu::always_inline]] inline void sum6_avx2(const Corners& c, double* out) {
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

[[gnu::always_inline]] inline double sum1_avx2(const Corners& c, int o) {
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
#endif

// Whole lookups per kernel (everything inlined into one function each).
inline BridgeValues no_bridge(const TableData& t, double dr, LookupStatus why) noexcept {
  BridgeValues v;
  v.status = why;
  v.dstar_rupture = dr;
  v.error_bound = t.stats.max_rel_err;
  return v;
}

inline BridgeValues to_values_of(const TableData& t, const double* o, double dstar_rupture) noexcept {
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


// One kernel set's entry points, from its corner sums (SUM6: all outputs, SUM1: one).
#define PENDULAR_TABLE_KERNELS(name, SUM6, SUM1)                                                 \
  BridgeValues lookup_##name(const TableData& t, double r, double ustar, double dstar) noexcept { \
    PENDULAR_LOOKUP_BODY(SUM6, SUM1)                                                            \
  }                                                                                             \
  BridgeTable::Force force_##name(const TableData& t, double r, double ustar, double dstar) noexcept { \
    PENDULAR_FORCE_BODY(SUM1)                                                                   \
  }                                                                                             \
  /* the same compiled front as the lookup, so a bit-identical d*_rupt */                       \
  bool rupture_##name(const TableData& t, double r, double ustar, double* dr) noexcept {        \
    Corners c;                                                                                  \
    return front(t, t.ax_r.grid(r), t.ax_u.grid(ustar), 0.0, c, dr) >= 0;                       \
  }                                                                                             \
  bool outputs_##name(const TableData& t, double gx, double gy, double s, NodeValues& out) noexcept { \
    Corners c;                                                                                  \
    std::size_t cols[4];                                                                        \
    if (!cell_xy(t, gx, gy, c, cols)) return false;                                             \
    cell_s(t, std::clamp(s, 0.0, 1.0), cols, c);                                                \
    SUM6(c, out.data());                                                                        \
    return true;                                                                                \
  }

}  // namespace
}  // namespace pendular::tables::detail
