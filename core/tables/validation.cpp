#include "tables/validation.h"

#include <algorithm>
#include <cmath>

#include "tables/column.h"
#include "tables/parallel.h"

namespace pendular::tables::detail {
namespace {

constexpr std::size_t kMaxProbes = 256;  // per direction; a deterministic stride subsample

struct Probe {
  double x, y;
};

// Cells the table answers for: built and intersecting the domain (margin cells are not).
bool cell_ok(const TableData& t, int i, int j) {
  return i >= 0 && j >= 0 && i + 1 < t.ax_r.n && j + 1 < t.ax_u.n &&
         t.cell_built[static_cast<std::size_t>(i) * (t.ax_u.n - 1) + j] &&
         cell_intersects_domain(t, i, j, 1e-9);
}

std::vector<Probe> subsample(std::vector<Probe> p) {
  if (p.size() <= kMaxProbes) return p;
  std::vector<Probe> out;
  const double step = static_cast<double>(p.size()) / kMaxProbes;
  for (std::size_t k = 0; k < kMaxProbes; ++k)
    out.push_back(p[static_cast<std::size_t>(static_cast<double>(k) * step)]);
  return out;
}

double max_error(const TableData& t, const std::vector<Probe>& probes,
                 const std::vector<double>& sigma, int threads, long long* solves,
                 MaskCheck* mask = nullptr) {
  std::vector<double> err(probes.size(), 0.0);
  std::vector<long long> sv(probes.size(), 0);
  std::vector<MaskCheck> mk(probes.size());
  parallel_for(probes.size(), threads, [&](std::size_t n) {
    err[n] = probe_error(t, probes[n].x, probes[n].y, sigma, &sv[n], &mk[n]);
  });
  for (long long v : sv) *solves += v;
  if (mask)
    for (const MaskCheck& m : mk) mask->merge(m);
  double m = 0;
  for (double e : err) m = std::max(m, e);
  return m;
}

}  // namespace

double probe_error(const TableData& t, double x, double y, const std::vector<double>& sigma,
                   long long* solves, MaskCheck* mask) {
  const Column ref = compute_column(t.ax_r.unmap(x), t.theta_rad, t.ax_u.unmap(y), sigma);
  *solves += ref.solves;
  if (!ref.ok) return 1.0;
  double dr_tab;
  if (!eval_rupture(t, x, y, &dr_tab)) return 1.0;
  double worst = 0;
  for (std::size_t k = 0; k < sigma.size(); ++k) {
    const double d = ref.dstar_rupture * (1 - sigma[k] * sigma[k]);
    // Beyond the table's rupture the table says "no bridge"; measure it as the error of the
    // rupture bridge instead, so the estimate stays graded (and scales like h^4) on coarse grids.
    NodeValues o;
    if (!eval_outputs(t, x, y, std::sqrt(std::max(0.0, 1 - d / dr_tab)), o)) return 1.0;
    const double d1_ref = ref.values[k][kDelta1];
    const bool ref_ok = d1_ref <= t.delta1_max, tab_ok = o[kDelta1] <= t.delta1_max;
    if (mask) {
      if (!ref_ok) ++mask->points;
      if (ref_ok != tab_ok) {
        ++mask->mismatches;
        mask->band_rad = std::max(mask->band_rad, std::abs(d1_ref - t.delta1_max));
      }
    }
    if (!ref_ok && !tab_ok) continue;  // neither serves a bridge here
    for (int q : {int{kF}, int{kV}}) {
      const double want = ref.values[k][q];
      if (!(want > 0)) continue;  // only a continued (not admissible) reference can be <= 0
      worst = std::max(worst, std::abs(fv_of_interpolated(t, o[q]) - want) / want);
    }
  }
  return worst;
}

Validation validate_table(const TableData& t, int threads) {
  Validation v;
  const int nr = t.ax_r.n, nu = t.ax_u.n, ns = t.ns;
  const double hx = t.ax_r.h(), hy = t.ax_u.h();
  std::vector<double> s_mid, s_node;
  for (int k = 0; k + 1 < ns; ++k) s_mid.push_back((k + 0.5) / (ns - 1));
  for (int k = 1; k < ns; ++k) s_node.push_back(static_cast<double>(k) / (ns - 1));
  for (double extra : {0.01, 0.03}) {
    s_mid.push_back(extra);
    s_node.push_back(extra);
  }
  std::vector<Probe> pz, px, py, pc;
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nu; ++j) {
      const double x = t.ax_r.node(i), y = t.ax_u.node(j);
      if (cell_ok(t, i, j) || cell_ok(t, i - 1, j) || cell_ok(t, i, j - 1) || cell_ok(t, i - 1, j - 1))
        pz.push_back({x, y});
      if (i + 1 < nr && (cell_ok(t, i, j) || cell_ok(t, i, j - 1))) px.push_back({x + 0.5 * hx, y});
      if (j + 1 < nu && (cell_ok(t, i, j) || cell_ok(t, i - 1, j))) py.push_back({x, y + 0.5 * hy});
      if (cell_ok(t, i, j)) pc.push_back({x + 0.5 * hx, y + 0.5 * hy});
    }
  pz = subsample(pz);
  pc = subsample(pc);
  v.err_s = max_error(t, pz, s_mid, threads, &v.solves);
  v.err_r = max_error(t, subsample(px), s_node, threads, &v.solves);
  v.err_u = max_error(t, subsample(py), s_node, threads, &v.solves);
  v.err_centre = max_error(t, pc, s_mid, threads, &v.solves, &v.mask);
  v.centre_points = static_cast<int>(pc.size() * s_mid.size());
  return v;
}

}  // namespace pendular::tables::detail
