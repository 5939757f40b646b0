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

// The tricubic sum over the 8 corners' data (8 derivative terms x 6 outputs each). Corner
// (a, b) of the cell has its two s-corners adjacent in memory at h[a*2+b]; the weight of term
// (dx, dy, dz) at corner (a, b, c) is wxy[a*2+b][dx*2+dy] * Bz[c][dz].
static_assert(kOutputs == 6, "the kernels below are written for 6 outputs");

// Each of the 4 column corners accumulates into its own registers and they are summed at the
// end: one long chain of dependent additions would be bound by the add latency, not by
// throughput (measured: 2x slower).

// Portable kernel: three 2-wide vectors per corner (SSE2 on x86-64 without any -march flag).
void accumulate_generic(const double* const h[4], const double wxy[4][4], const Basis& bz,
                        double* acc) {
  typedef double v2 __attribute__((vector_size(16)));
  v2 a[4][3];
  for (int ab = 0; ab < 4; ++ab) {
    v2 a0 = {0, 0}, a1 = {0, 0}, a2 = {0, 0};
    for (int c = 0; c < 2; ++c)
      for (int q = 0; q < 4; ++q)
        for (int dz = 0; dz < 2; ++dz) {
          const double w = wxy[ab][q] * bz.b[c][dz];
          const v2 wv = {w, w};
          const double* hd = h[ab] + c * kNodeStride + (q * 2 + dz) * kOutputs;
          v2 h0, h1, h2;
          std::memcpy(&h0, hd, sizeof h0);
          std::memcpy(&h1, hd + 2, sizeof h1);
          std::memcpy(&h2, hd + 4, sizeof h2);
          a0 += wv * h0;
          a1 += wv * h1;
          a2 += wv * h2;
        }
    a[ab][0] = a0;
    a[ab][1] = a1;
    a[ab][2] = a2;
  }
  for (int v = 0; v < 3; ++v) {
    const v2 sum = (a[0][v] + a[1][v]) + (a[2][v] + a[3][v]);
    acc[2 * v] = sum[0];
    acc[2 * v + 1] = sum[1];
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// Same sum with AVX2 + FMA, compiled for this one function (no global -march flag) and chosen
// at run time only on CPUs that have both: 4 + 2 outputs per fused multiply-add.
__attribute__((target("avx2,fma"))) void accumulate_avx2(const double* const h[4],
                                                          const double wxy[4][4], const Basis& bz,
                                                          double* acc) {
  __m256d a0[4];
  __m128d a1[4];
  for (int ab = 0; ab < 4; ++ab) {
    __m256d x0 = _mm256_setzero_pd(), y0 = _mm256_setzero_pd();
    __m128d x1 = _mm_setzero_pd(), y1 = _mm_setzero_pd();
    for (int c = 0; c < 2; ++c)
      for (int q = 0; q < 4; ++q) {
        // dz = 0 and dz = 1 into separate registers: two independent chains per corner.
        const double* hd = h[ab] + c * kNodeStride + q * 2 * kOutputs;
        const __m256d w0 = _mm256_set1_pd(wxy[ab][q] * bz.b[c][0]);
        const __m256d w1 = _mm256_set1_pd(wxy[ab][q] * bz.b[c][1]);
        x0 = _mm256_fmadd_pd(w0, _mm256_loadu_pd(hd), x0);
        x1 = _mm_fmadd_pd(_mm256_castpd256_pd128(w0), _mm_loadu_pd(hd + 4), x1);
        y0 = _mm256_fmadd_pd(w1, _mm256_loadu_pd(hd + kOutputs), y0);
        y1 = _mm_fmadd_pd(_mm256_castpd256_pd128(w1), _mm_loadu_pd(hd + kOutputs + 4), y1);
      }
    a0[ab] = _mm256_add_pd(x0, y0);
    a1[ab] = _mm_add_pd(x1, y1);
  }
  _mm256_storeu_pd(acc, _mm256_add_pd(_mm256_add_pd(a0[0], a0[1]), _mm256_add_pd(a0[2], a0[3])));
  _mm_storeu_pd(acc + 4, _mm_add_pd(_mm_add_pd(a1[0], a1[1]), _mm_add_pd(a1[2], a1[3])));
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
  t.cell_built.assign(static_cast<std::size_t>(nr - 1) * (nu - 1), 0);
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nu; ++j)
      t.cell_built[static_cast<std::size_t>(i) * (nu - 1) + j] =
          t.column_built[t.col(i, j)] && t.column_built[t.col(i + 1, j)] &&
          t.column_built[t.col(i, j + 1)] && t.column_built[t.col(i + 1, j + 1)];

  auto cb = [&](int i, int j) { return t.column_built[t.col(i, j)] != 0; };
  // log d*_rupt: f, fx, fy, fxy (fxy = D_y of fx).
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
    return t.herm[t.node(i, j, k) * kNodeStride + static_cast<std::size_t>(d) * kOutputs + o];
  };
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nu; ++j)
      if (cb(i, j))
        for (int k = 0; k < ns; ++k)
          for (int o = 0; o < kOutputs; ++o) H(i, j, k, 0, o) = t.values[t.node(i, j, k)][o];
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

bool eval_rupture(const TableData& t, double x, double y, double* log_rupt) noexcept {
  double tx, ty;
  int i, j;
  if (!find_cell(t, x, y, i, j, tx, ty)) return false;
  const Basis bx(tx), by(ty);
  double acc = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const auto& h = t.rupt_herm[t.col(i + a, j + b)];
      acc += bx.b[a][0] * (by.b[b][0] * h[0] + by.b[b][1] * h[2]) +
             bx.b[a][1] * (by.b[b][0] * h[1] + by.b[b][1] * h[3]);
    }
  *log_rupt = acc;
  return true;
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
          const double* hd = h + d * kOutputs;
          for (int o = 0; o < kOutputs; ++o) acc[o] += w * hd[o];
        }
      }
  for (int o = 0; o < kOutputs; ++o) out[o] = acc[o];
  return true;
}

int eval_at_distance(const TableData& t, double x, double y, double dstar, double* dstar_rupture,
                     NodeValues& out) noexcept {
  double tx, ty;
  int i, j;
  if (!find_cell(t, x, y, i, j, tx, ty)) return -1;
  const Basis bx(tx), by(ty);
  // Rupture distance: bicubic in the same cell.
  double lr = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const auto& h = t.rupt_herm[t.col(i + a, j + b)];
      lr += bx.b[a][0] * (by.b[b][0] * h[0] + by.b[b][1] * h[2]) +
            bx.b[a][1] * (by.b[b][0] * h[1] + by.b[b][1] * h[3]);
    }
  // exp(-lr) keeps the division off the critical path exp -> s -> cell in s.
  // The rupture test uses the returned d*_rupt itself, so lookup(rupture_distance()) is a bridge.
  const double inv_dr = std::exp(-lr);
  const double frac = std::max(dstar, 0.0) * inv_dr;
  const double dr = 1.0 / inv_dr;
  *dstar_rupture = dr;
  if (dstar > dr) return 0;
  const double s = std::sqrt(std::max(0.0, 1.0 - frac));
  double tz;
  const int k = locate(s, 0.0, t.inv_hs, t.ns, tz);
  const Basis bz(tz);
  const double* h[4];
  double wxy[4][4];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      h[a * 2 + b] = &t.herm[t.node(i + a, j + b, k) * kNodeStride];
      for (int q = 0; q < 4; ++q) wxy[a * 2 + b][q] = bx.b[a][q >> 1] * by.b[b][q & 1];
    }
  double acc[kOutputs];
  accumulate(h, wxy, bz, acc);
  for (int o = 0; o < kOutputs; ++o) out[o] = acc[o];
  return 1;
}

BridgeValues to_values(const NodeValues& o, double dstar_rupture, double error_bound) noexcept {
  BridgeValues v;
  v.status = LookupStatus::bridge;
  v.exists = true;
  v.fstar = std::exp(o[kLogF]);
  v.vstar = std::exp(o[kLogV]);
  v.delta1_rad = o[kDelta1];
  v.delta2_rad = o[kDelta2];
  v.pi_rr = o[kPiRR];
  v.pi_zz = o[kPiZZ];
  v.sstar = 2 * v.pi_rr + v.pi_zz;
  v.dstar_rupture = dstar_rupture;
  v.error_bound = error_bound;
  return v;
}

}  // namespace pendular::tables::detail
