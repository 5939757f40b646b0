// Hermite data (finalize) and tensor-product cubic Hermite evaluation.
#include <algorithm>
#include <cmath>
#include <cstring>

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

// Cubic Hermite basis on t in [0, 1]: b[corner][derivative].
struct Basis {
  double b[2][2];
  explicit Basis(double t) {
    const double t2 = t * t, t3 = t2 * t;
    b[0][0] = 2 * t3 - 3 * t2 + 1;
    b[0][1] = t3 - 2 * t2 + t;
    b[1][0] = -2 * t3 + 3 * t2;
    b[1][1] = t3 - t2;
  }
};

// Cell index and local coordinate of c on an axis with n nodes (clamped to the end cells);
// inv_h is the inverse cell width.
inline int locate(double c, double lo, double inv_h, int n, double& t) {
  // Clamp first, then truncate (u >= 0): no floor call, and NaN-free for finite input.
  const double u = std::clamp((c - lo) * inv_h, 0.0, n - 1.0);
  const int i = std::min(static_cast<int>(u), n - 2);
  t = std::min(u - i, 1.0);
  return i;
}

// The built cell containing (x, y). A point on a cell edge (within 1e-9 of the cell width,
// since node coordinates carry rounding) also belongs to the neighbour across that edge, which
// is used when the located cell is not built: the interpolant is continuous, so both agree.
// Returns false if no built cell contains the point.
inline bool find_cell(const TableData& t, double x, double y, int& i, int& j, double& tx,
                      double& ty) {
  i = locate(x, t.ax_r.lo, t.inv_hx, t.ax_r.n, tx);
  j = locate(y, t.ax_u.lo, t.inv_hy, t.ax_u.n, ty);
  const int nr1 = t.ax_r.n - 1, nu1 = t.ax_u.n - 1;
  if (t.cell_built[static_cast<std::size_t>(i) * nu1 + j]) return true;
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

// The tricubic sum over the 8 corners' data. Corner (a, b) of the cell has its two s-corners
// (c = 0, 1) adjacent in memory at h[a*2+b]; the weight of term d = dx*4 + dy*2 + dz at corner
// (a, b, c) is wxy[a*2+b][dx*2+dy] * Bz[c][dz]. Per corner the 8 weights form two 4-vectors
// and each output's 8 terms are contiguous, so a corner costs 2 multiply-adds per output.
// (The weights are built in registers: storing 8 scalars and reloading them as a vector stalls
// store-to-load forwarding, which cost more than the arithmetic.)
static_assert(kOutputs == 6 && kDerivs == 8, "the kernels below are written for 6 x 8 terms");

// Portable kernel (2-wide vectors: SSE2 on x86-64 without any -march flag). The weights are
// built in registers: storing 8 scalars and reloading them as vectors stalls store forwarding.
void accumulate_generic(const double* const h[4], const double wxy[4][4], const Basis& bz,
                        double* acc) {
  typedef double v2 __attribute__((vector_size(16)));
  v2 a[kOutputs] = {};
  for (int ab = 0; ab < 4; ++ab)
    for (int c = 0; c < 2; ++c) {
      const v2 bzv = {bz.b[c][0], bz.b[c][1]};
      v2 wv[4];
      for (int q = 0; q < 4; ++q) wv[q] = wxy[ab][q] * bzv;
      const double* hc = h[ab] + c * kNodeStride;
      for (int o = 0; o < kOutputs; ++o) {
        v2 hv[4];
        std::memcpy(hv, hc + o * kDerivs, sizeof hv);
        a[o] += (wv[0] * hv[0] + wv[1] * hv[1]) + (wv[2] * hv[2] + wv[3] * hv[3]);
      }
    }
  for (int o = 0; o < kOutputs; ++o) acc[o] = a[o][0] + a[o][1];
}

#if defined(__x86_64__) && defined(__GNUC__)
// Same sum with AVX2 + FMA, compiled for this one function (no global -march flag) and chosen
// at run time only on CPUs that have both. Loop order: weights of all 8 corners first (in
// registers / full-width stack slots), then per output two independent chains of 8 fused
// multiply-adds: the 6 outputs' 12 chains overlap, instead of 6 chains of 16 in a row.
__attribute__((target("avx2,fma"))) void accumulate_avx2(const double* const h[4],
                                                          const double wxy[4][4], const Basis& bz,
                                                          double* acc) {
  __m256d w0[8], w1[8];
  const double* hn[8];
  for (int ab = 0; ab < 4; ++ab)
    for (int c = 0; c < 2; ++c) {
      // (wxy0 bz0, wxy0 bz1, wxy1 bz0, wxy1 bz1) and the same for wxy2, wxy3.
      const __m256d bzv = _mm256_setr_pd(bz.b[c][0], bz.b[c][1], bz.b[c][0], bz.b[c][1]);
      const int n = ab * 2 + c;
      w0[n] = _mm256_mul_pd(_mm256_setr_pd(wxy[ab][0], wxy[ab][0], wxy[ab][1], wxy[ab][1]), bzv);
      w1[n] = _mm256_mul_pd(_mm256_setr_pd(wxy[ab][2], wxy[ab][2], wxy[ab][3], wxy[ab][3]), bzv);
      hn[n] = h[ab] + c * kNodeStride;
    }
  __m256d sums[kOutputs];
  for (int o = 0; o < kOutputs; ++o) {
    __m256d x = _mm256_setzero_pd(), y = _mm256_setzero_pd();
    for (int n = 0; n < 8; ++n) {
      x = _mm256_fmadd_pd(w0[n], _mm256_loadu_pd(hn[n] + o * kDerivs), x);
      y = _mm256_fmadd_pd(w1[n], _mm256_loadu_pd(hn[n] + o * kDerivs + 4), y);
    }
    sums[o] = _mm256_add_pd(x, y);
  }
  // Horizontal sums, two outputs per step.
  for (int o = 0; o < kOutputs; o += 2) {
    const __m256d hs = _mm256_hadd_pd(sums[o], sums[o + 1]);  // (o0+o1, p0+p1, o2+o3, p2+p3)
    _mm_storeu_pd(acc + o, _mm_add_pd(_mm256_castpd256_pd128(hs), _mm256_extractf128_pd(hs, 1)));
  }
}
const bool kUseAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
constexpr bool kUseAvx2 = false;
#endif

inline void accumulate(const double* const h[4], const double wxy[4][4], const Basis& bz,
                       double* acc) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (kUseAvx2) return accumulate_avx2(h, wxy, bz, acc);
#endif
  accumulate_generic(h, wxy, bz, acc);
}

}  // namespace

void finalize(TableData& t) {
  const int nr = t.ax_r.n, nu = t.ax_u.n, ns = t.ns;
  t.inv_hx = 1.0 / t.ax_r.h();
  t.inv_hy = 1.0 / t.ax_u.h();
  t.inv_hs = ns - 1.0;
  t.log_fv = t.spec.blanket;
  t.cell_built.assign(static_cast<std::size_t>(nr - 1) * (nu - 1), 0);
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nu; ++j)
      t.cell_built[static_cast<std::size_t>(i) * (nu - 1) + j] =
          t.column_built[t.col(i, j)] && t.column_built[t.col(i + 1, j)] &&
          t.column_built[t.col(i, j + 1)] && t.column_built[t.col(i + 1, j + 1)];

  auto cb = [&](int i, int j) { return t.column_built[t.col(i, j)] != 0; };
  // log d*_rupt: f, fx, fy, fxy (fxy = D_y of fx). (Interpolating 1/d*_rupt instead would save
  // the lookup an exp but needs 2.4x the nodes for the paper's scene at 1e-4: measured.)
  const std::size_t ncol = static_cast<std::size_t>(nr) * nu;
  t.rupt_herm.assign(ncol, {0, 0, 0, 0});
  for (std::size_t c = 0; c < ncol; ++c) t.rupt_herm[c][0] = t.log_rupture[c];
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
            H(i, j, k, 0, o) = interpolated_of_stored(t, o, t.values[t.node(i, j, k)][o]);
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
}

bool eval_rupture(const TableData& t, double x, double y, double* dstar_rupture) noexcept {
  NodeValues unused;
  return eval_at_distance(t, x, y, 0.0, dstar_rupture, unused) >= 0;
}

bool eval_outputs(const TableData& t, double x, double y, double s, NodeValues& out) noexcept {
  double tx, ty, tz;
  int i, j;
  if (!find_cell(t, x, y, i, j, tx, ty)) return false;
  const int k = locate(s, 0.0, t.inv_hs, t.ns, tz);
  const Basis bx(tx), by(ty), bz(tz);
  double acc[kOutputs] = {};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double* h = &t.herm[t.node(i + a, j + b, k + c) * kNodeStride];
        for (int d = 0; d < kDerivs; ++d) {
          const double w = bx.b[a][(d >> 2) & 1] * by.b[b][(d >> 1) & 1] * bz.b[c][d & 1];
          for (int o = 0; o < kOutputs; ++o) acc[o] += w * h[o * kDerivs + d];
        }
      }
  for (int o = 0; o < kOutputs; ++o) out[o] = acc[o];
  return true;
}

namespace {

// A lookup in two phases: prepare runs the dependent chain cell -> log d*_rupt -> exp -> s ->
// cell in s, accumulate the corner sum. (Interleaving the phases of 8 independent lookups was
// measured: no gain, the lookup is throughput-bound.)
struct Prepared {
  int status = -1;  // -1 no cell, 0 beyond rupture, 1 bridge
  double dr = 0;
  const double* h[4];
  double wxy[4][4];
  Basis bz{0.0};
};

inline void prepare(const TableData& t, double x, double y, double dstar, Prepared& p) noexcept {
  double tx, ty;
  int i, j;
  if (!find_cell(t, x, y, i, j, tx, ty)) {
    p.status = -1;
    return;
  }
  const Basis bx(tx), by(ty);
  // log d*_rupt: bicubic in the same cell.
  double lr = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const auto& h = t.rupt_herm[t.col(i + a, j + b)];
      lr += bx.b[a][0] * (by.b[b][0] * h[0] + by.b[b][1] * h[2]) +
            bx.b[a][1] * (by.b[b][0] * h[1] + by.b[b][1] * h[3]);
    }
  // exp(-lr) keeps the division off the critical path to s. The rupture test uses the returned
  // d*_rupt itself, so lookup(rupture_distance()) is a bridge.
  const double inv_dr = std::exp(-lr);
  const double frac = std::max(dstar, 0.0) * inv_dr;
  p.dr = 1.0 / inv_dr;
  if (dstar > p.dr) {
    p.status = 0;
    return;
  }
  const double s = std::sqrt(std::max(0.0, 1.0 - frac));
  double tz;
  const int k = locate(s, 0.0, t.inv_hs, t.ns, tz);
  p.bz = Basis(tz);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      p.h[a * 2 + b] = &t.herm[t.node(i + a, j + b, k) * kNodeStride];
      for (int m = 0; m < 4; ++m) p.wxy[a * 2 + b][m] = bx.b[a][m >> 1] * by.b[b][m & 1];
    }
  p.status = 1;
}

}  // namespace

int eval_at_distance(const TableData& t, double x, double y, double dstar, double* dstar_rupture,
                     NodeValues& out) noexcept {
  Prepared p;
  prepare(t, x, y, dstar, p);
  if (p.status < 0) return -1;
  *dstar_rupture = p.dr;
  if (p.status == 0) return 0;
  accumulate(p.h, p.wxy, p.bz, out.data());
  return 1;
}

// One output's corner sum: the same terms as accumulate() for output o (summed in another order,
// so equal to rounding).
double accumulate_one(const double* const h[4], const double wxy[4][4], const Basis& bz, int o) noexcept {
  double a0 = 0, a1 = 0;
  for (int ab = 0; ab < 4; ++ab)
    for (int c = 0; c < 2; ++c) {
      const double* hc = h[ab] + c * kNodeStride + o * kDerivs;
      for (int q = 0; q < 4; ++q) {
        a0 += wxy[ab][q] * bz.b[c][0] * hc[2 * q];
        a1 += wxy[ab][q] * bz.b[c][1] * hc[2 * q + 1];
      }
    }
  return a0 + a1;
}

BridgeValues to_values(const TableData& t, const NodeValues& o, double dstar_rupture) noexcept {
  BridgeValues v;
  v.status = LookupStatus::bridge;
  v.exists = true;
  v.fstar = fv_of_interpolated(t, o[kLogF]);
  v.vstar = fv_of_interpolated(t, o[kLogV]);
  v.delta1_rad = o[kDelta1];
  v.delta2_rad = o[kDelta2];
  v.pi_rr = o[kPiRR];
  v.pi_zz = o[kPiZZ];
  v.sstar = 2 * v.pi_rr + v.pi_zz;
  v.dstar_rupture = dstar_rupture;
  v.error_bound = t.stats.max_rel_err;
  return v;
}

}  // namespace pendular::tables::detail

namespace pendular::tables {

// The hot path, in the same translation unit as the kernels so that everything inlines.
BridgeValues BridgeTable::lookup(double r, double ustar, double dstar) const noexcept {
  BridgeValues v;
  const detail::TableData* t = data_.get();
  if (!t || !detail::domain_contains(*t, r, ustar, detail::kDomainTol) || std::isnan(dstar)) return v;
  detail::NodeValues o;
  double dr = 0;
  const int st = detail::eval_at_distance(*t, t->ax_r.map(r), t->ax_u.map(ustar), dstar, &dr, o);
  if (st < 0) return v;
  if (st == 0) {
    v.status = LookupStatus::no_bridge;
    v.dstar_rupture = dr;
    v.error_bound = t->stats.max_rel_err;
    return v;
  }
  return detail::to_values(*t, o, dr);
}

BridgeTable::Force BridgeTable::lookup_force(double r, double ustar, double dstar) const noexcept {
  Force f;
  const detail::TableData* t = data_.get();
  if (!t || !detail::domain_contains(*t, r, ustar, detail::kDomainTol) || std::isnan(dstar)) return f;
  detail::Prepared p;
  detail::prepare(*t, t->ax_r.map(r), t->ax_u.map(ustar), dstar, p);
  if (p.status < 0) return f;
  f.dstar_rupture = p.dr;
  if (p.status == 0) {
    f.status = LookupStatus::no_bridge;
    return f;
  }
  f.status = LookupStatus::bridge;
  f.fstar = detail::fv_of_interpolated(*t, detail::accumulate_one(p.h, p.wxy, p.bz, detail::kLogF));
  return f;
}

}  // namespace pendular::tables
