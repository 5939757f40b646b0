#include "tables/accuracy.h"

#include <algorithm>
#include <cmath>

#include "bridge/branch.h"
#include "tables/parallel.h"
#include "tables/table_data.h"

namespace pendular::tables {
namespace {

// SplitMix64: one independent stream per point, so results do not depend on the thread count.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

struct PointResult {
  bool used = false;
  bool no_admissible = false, mismatch = false;
  double ef = 0, ev = 0, eo = 0, er = 0;
  double vref = 0, fref = 0, abs_v = 0, abs_f = 0;
};

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

}  // namespace

AccuracyReport measure_accuracy(const BridgeTable& table, int n_points, std::uint64_t seed,
                                int threads) {
  AccuracyReport rep;
  const detail::TableData* t = table.data();
  if (!t || n_points < 1) return rep;
  const double theta_deg = t->spec.theta_deg;
  std::vector<PointResult> res(static_cast<std::size_t>(n_points));
  detail::parallel_for(res.size(), threads, [&](std::size_t n) {
    Rng rng{seed ^ (0x632be59bd9b4e019ull * (n + 1))};
    double r = 1, u = 0;
    for (int tries = 0; tries < 100000; ++tries) {
      r = t->ax_r.unmap(t->ax_r.lo + rng.uniform() * (t->ax_r.hi - t->ax_r.lo));
      u = t->ax_u.unmap(t->ax_u.lo + rng.uniform() * (t->ax_u.hi - t->ax_u.lo));
      if (detail::domain_contains(*t, r, u, 0.0)) break;
    }
    const bridge::RuptureResult rup = bridge::rupture(r, theta_deg, u);
    if (rup.status != bridge::Status::ok) return;
    const double d = rng.uniform() * rup.dstar_rupture;
    const bridge::AtDistanceResult ref = bridge::at_distance(r, theta_deg, u, d);
    const BridgeValues tab = table.lookup(r, u, d);
    PointResult& p = res[n];
    p.no_admissible = tab.status == LookupStatus::no_admissible_bridge;
    // Below both rupture distances, a disagreement on existence is the admissibility boundary's.
    if (d < tab.dstar_rupture && (ref.status == bridge::Status::ok) != tab.exists) p.mismatch = true;
    if (ref.status != bridge::Status::ok || !tab.exists) return;
    const bridge::BridgeState& b = ref.bridge;
    p.used = true;
    p.ef = rel(tab.fstar, b.fstar);
    p.ev = rel(tab.vstar, b.vstar);
    p.eo = std::max({rel(tab.delta1_rad, b.delta1_rad), rel(tab.delta2_rad, b.delta2_rad),
                     rel(tab.sstar, b.sstar), rel(tab.pi_rr, b.pi_rr), rel(tab.pi_zz, b.pi_zz)});
    p.er = rel(tab.dstar_rupture, rup.dstar_rupture);
    p.vref = b.vstar;
    p.fref = b.fstar;
    p.abs_v = std::abs(tab.vstar - b.vstar);
    p.abs_f = std::abs(tab.fstar - b.fstar);
  });
  std::vector<double> ef, ev;
  rep.min_vstar = rep.min_fstar = INFINITY;
  for (const PointResult& p : res) {
    rep.no_admissible_points += p.no_admissible;
    rep.mask_mismatches += p.mismatch;
    if (!p.used) {
      ++rep.skipped;
      continue;
    }
    ++rep.points;
    ef.push_back(p.ef);
    ev.push_back(p.ev);
    rep.max_rel_err_other = std::max(rep.max_rel_err_other, p.eo);
    rep.max_rel_err_rupture = std::max(rep.max_rel_err_rupture, p.er);
    rep.min_vstar = std::min(rep.min_vstar, p.vref);
    rep.min_fstar = std::min(rep.min_fstar, p.fref);
    rep.max_abs_err_v = std::max(rep.max_abs_err_v, p.abs_v);
    rep.max_abs_err_f = std::max(rep.max_abs_err_f, p.abs_f);
    if (p.vref < rep.small_v) {
      ++rep.small_v_points;
      rep.max_abs_err_small_v = std::max(rep.max_abs_err_small_v, p.abs_v);
    }
  }
  if (rep.points == 0) rep.min_vstar = rep.min_fstar = 0;
  rep.max_rel_err_f = ef.empty() ? 0 : *std::max_element(ef.begin(), ef.end());
  rep.max_rel_err_v = ev.empty() ? 0 : *std::max_element(ev.begin(), ev.end());
  rep.p99_rel_err_f = percentile(ef, 0.99);
  rep.p99_rel_err_v = percentile(ev, 0.99);
  return rep;
}

}  // namespace pendular::tables
