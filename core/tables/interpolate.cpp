// Hermite data (finalize) and tensor-product cubic Hermite evaluation.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "tables/lookup_kernels.h"
#include "tables/lookup_kernels.inc"
#include "tables/table_data.h"

namespace pendular::tables::detail {

const LogTable kLogTable;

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
  return lookup_kernels().outputs(t, (x - t.ax_r.lo) * t.ax_r.inv_h, (y - t.ax_u.lo) * t.ax_u.inv_h, s, out);
}

bool rupture_at(const TableData& t, double r, double ustar, double* dstar_rupture) noexcept {
  return lookup_kernels().rupture(t, r, ustar, dstar_rupture);
}

BridgeValues to_values(const TableData& t, const NodeValues& o, double dstar_rupture) noexcept {
  return to_values_of(t, o.data(), dstar_rupture);
}

BridgeValues lookup_portable(const TableData& t, double r, double ustar, double dstar) noexcept {
  return kLookupPortable.lookup(t, r, ustar, dstar);
}
bool lookup_uses_avx2() noexcept { return &lookup_kernels() != &kLookupPortable; }

}  // namespace pendular::tables::detail

namespace pendular::tables {

// The hot paths: one indirect call into the process's kernel set (lookup_kernels.h).
BridgeValues BridgeTable::lookup(double r, double ustar, double dstar) const noexcept {
  const detail::TableData* t = data_.get();
  if (!t) return {};
  static const detail::LookupKernels& k = detail::lookup_kernels();
  return k.lookup(*t, r, ustar, dstar);
}

BridgeTable::Force BridgeTable::lookup_force(double r, double ustar, double dstar) const noexcept {
  const detail::TableData* t = data_.get();
  if (!t) return {};
  static const detail::LookupKernels& k = detail::lookup_kernels();
  return k.force(*t, r, ustar, dstar);
}

}  // namespace pendular::tables
