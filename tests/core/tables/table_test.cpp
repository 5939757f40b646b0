#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "bridge/branch.h"
#include "fixtures.h"
#include "tables/column.h"
#include "tables/table_data.h"

namespace pendular::tables {
namespace {

using test::paper_scene;
using test::scene_table;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Random (r, u*) points inside the table's domain.
std::vector<std::pair<double, double>> domain_points(const BridgeTable& t, int n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::pair<double, double>> p;
  while (static_cast<int>(p.size()) < n) {
    const double r = 1 + (t.r_max() - 1) * U(g);
    const double u = t.ustar_min() + (t.ustar_max() - t.ustar_min()) * U(g);
    if (t.in_domain(r, u)) p.emplace_back(r, u);
  }
  return p;
}

TEST(BridgeTable, SceneDomainIsWhatPairsReach) {
  const BridgeTable& t = scene_table();
  EXPECT_NEAR(t.ustar_min(), 20e3 * 0.0145e-3 / 0.073, 1e-12);
  EXPECT_NEAR(t.ustar_max(), 20e3 * 0.0435e-3 / 0.073, 1e-12);
  EXPECT_NEAR(t.r_max(), 3.0, 1e-12);
  // Corners of the triangle 1 <= r <= u*/u*min.
  EXPECT_TRUE(t.in_domain(1.0, t.ustar_min()));
  EXPECT_TRUE(t.in_domain(3.0, t.ustar_max()));
  EXPECT_TRUE(t.in_domain(2.0, 2 * t.ustar_min()));
  EXPECT_FALSE(t.in_domain(2.01, 2 * t.ustar_min()));
  // Only cells touching the triangle hold nodes: clearly fewer columns than the full grid.
  EXPECT_LT(t.stats().columns, static_cast<std::size_t>(t.stats().nr * t.stats().nu));
}

TEST(BridgeTable, ExactAtNodes) {
  const BridgeTable& t = scene_table();
  const detail::TableData& d = *t.data();
  int checked = 0;
  for (int i = 0; i < d.ax_r.n; ++i)
    for (int j = 0; j < d.ax_u.n; ++j) {
      const double r = d.ax_r.value(i), u = d.ax_u.value(j);
      if (!t.in_domain(r, u)) continue;
      const double dr = std::exp(d.log_rupture[d.col(i, j)]);
      EXPECT_NEAR(t.rupture_distance(r, u) / dr, 1.0, 1e-13);
      for (int k = 0; k < d.ns; ++k) {
        const double s = static_cast<double>(k) / (d.ns - 1);
        const detail::NodeValues& want = d.values[d.node(i, j, k)];
        detail::NodeValues got;
        ASSERT_TRUE(detail::eval_outputs(d, d.ax_r.node(i), d.ax_u.node(j), s, got));
        for (int o = 0; o < detail::kOutputs; ++o)
          EXPECT_NEAR(got[o], want[o], 1e-13 * std::max(1.0, std::abs(want[o])));
        // Through the public lookup (d* -> s has a square root at rupture: k >= 1 there).
        if (k == 0) continue;
        const BridgeValues v = t.lookup(r, u, dr * (1 - s * s));
        ASSERT_TRUE(v.exists);
        EXPECT_NEAR(v.fstar / want[detail::kF], 1.0, 1e-10);  // scene tables store F*, V*
        EXPECT_NEAR(v.vstar / want[detail::kV], 1.0, 1e-10);
        EXPECT_NEAR(v.delta1_rad / want[detail::kDelta1], 1.0, 1e-10);
        ++checked;
      }
    }
  EXPECT_GT(checked, 100);
}

TEST(BridgeTable, ErrorBoundHoldsAtRandomPoints) {
  const BridgeTable& t = scene_table();
  const AccuracyReport a = measure_accuracy(t, 600, 7, 2);
  EXPECT_GE(a.points, 590);
  EXPECT_LE(a.max_rel_err_f, 1e-4);
  EXPECT_LE(a.max_rel_err_v, 1e-4);
  EXPECT_LE(a.max_rel_err_other, 1e-4);
  EXPECT_LE(a.p99_rel_err_f, a.max_rel_err_f);
  EXPECT_GT(a.min_fstar, 0.0);  // F* never vanishes on the stable branch
  // The validation estimate stored in the table is itself below the target.
  EXPECT_LE(t.stats().max_rel_err, 1e-4);
  EXPECT_EQ(t.lookup(1.5, 8.0, 0.01).error_bound, t.stats().max_rel_err);
}

TEST(BridgeTable, AgreesWithAtDistanceAtSpotChecks) {
  const BridgeTable& t = scene_table();
  for (auto [r, u] : domain_points(t, 20, 11)) {
    const double dr = bridge::rupture(r, 20, u).dstar_rupture;
    for (double f : {0.0, 0.3, 0.9, 0.999}) {
      const auto ref = bridge::at_distance(r, 20, u, f * dr);
      ASSERT_EQ(ref.status, bridge::Status::ok);
      const BridgeValues v = t.lookup(r, u, f * dr);
      ASSERT_TRUE(v.exists) << r << " " << u << " " << f;
      EXPECT_LT(rel(v.fstar, ref.bridge.fstar), 1e-4);
      EXPECT_LT(rel(v.vstar, ref.bridge.vstar), 1e-4);
      EXPECT_LT(rel(v.delta2_rad, ref.bridge.delta2_rad), 1e-4);
      EXPECT_LT(rel(v.sstar, ref.bridge.sstar), 1e-4);
      EXPECT_LT(rel(v.pi_zz, ref.bridge.pi_zz), 1e-4);
    }
  }
}

TEST(BridgeTable, RuptureIsHandled) {
  const BridgeTable& t = scene_table();
  for (auto [r, u] : domain_points(t, 30, 3)) {
    const double dr = t.rupture_distance(r, u);
    const auto rup = bridge::rupture(r, 20, u);
    EXPECT_LT(rel(dr, rup.dstar_rupture), 1e-6);
    const BridgeValues below = t.lookup(r, u, dr * (1 - 1e-12));
    const BridgeValues at = t.lookup(r, u, dr);
    const BridgeValues above = t.lookup(r, u, dr * (1 + 1e-12));
    ASSERT_EQ(below.status, LookupStatus::bridge);
    ASSERT_EQ(at.status, LookupStatus::bridge);
    EXPECT_EQ(above.status, LookupStatus::no_bridge);
    EXPECT_FALSE(above.exists);
    EXPECT_EQ(above.dstar_rupture, dr);
    // Continuous approaching rupture, and the limit is the solver's rupture bridge.
    EXPECT_LT(rel(below.fstar, at.fstar), 1e-4);
    EXPECT_LT(rel(t.lookup(r, u, dr * (1 - 1e-8)).fstar, at.fstar), 1e-3);
    EXPECT_LT(rel(at.fstar, rup.bridge.fstar), 1e-4);
    EXPECT_LT(rel(at.vstar, rup.bridge.vstar), 1e-4);
  }
}

TEST(BridgeTable, ForceLookupAgreesWithFullLookup) {
  const BridgeTable& t = scene_table();
  for (auto [r, u] : domain_points(t, 200, 11)) {
    const double dr = t.rupture_distance(r, u);
    for (double f : {-0.01, 0.0, 0.3, 0.99, 1.0, 1.01}) {
      const BridgeValues full = t.lookup(r, u, f * dr);
      const BridgeTable::Force force = t.lookup_force(r, u, f * dr);
      ASSERT_EQ(force.status, full.status) << r << " " << u << " " << f;
      EXPECT_EQ(force.dstar_rupture, full.dstar_rupture);
      if (full.exists) {
        EXPECT_LT(rel(force.fstar, full.fstar), 1e-14);
      }
    }
  }
  EXPECT_EQ(t.lookup_force(0.5, 8.0, 0.0).status, LookupStatus::out_of_domain);
  EXPECT_EQ(t.lookup_force(1.5, 8.0, std::nan("")).status, LookupStatus::out_of_domain);
}

// The portable kernel (CPUs without AVX2 + FMA) and the one lookup() runs here agree (they sum
// in other orders and with or without fused multiply-adds), statuses included.
TEST(BridgeTable, PortableKernelAgreesWithLookup) {
  const BridgeTable& t = scene_table();
  const detail::TableData& d = *t.data();
  // On a CPU without AVX2 + FMA lookup() is the portable kernel: comparing it with itself would pass
  // whatever it computes.
  if (!detail::lookup_uses_avx2()) GTEST_SKIP() << "this CPU has no AVX2 + FMA: lookup() runs the portable kernel itself";
  for (auto [r, u] : domain_points(t, 300, 12)) {
    const double dr = t.rupture_distance(r, u);
    for (double f : {-0.01, 0.0, 0.25, 0.5, 0.9, 0.999, 1.01}) {
      const BridgeValues a = t.lookup(r, u, f * dr), b = detail::lookup_portable(d, r, u, f * dr);
      ASSERT_EQ(a.status, b.status) << r << " " << u << " " << f;
      EXPECT_LT(rel(b.dstar_rupture, a.dstar_rupture), 1e-14);
      if (!a.exists) continue;
      EXPECT_LT(rel(b.fstar, a.fstar), 1e-13);
      EXPECT_LT(rel(b.vstar, a.vstar), 1e-13);
      EXPECT_LT(rel(b.delta1_rad, a.delta1_rad), 1e-13);
      EXPECT_LT(rel(b.delta2_rad, a.delta2_rad), 1e-13);
      EXPECT_LT(rel(b.pi_rr, a.pi_rr), 1e-13);
      EXPECT_LT(rel(b.pi_zz, a.pi_zz), 1e-13);
    }
  }
  EXPECT_EQ(detail::lookup_portable(d, 0.5, 8.0, 0.0).status, LookupStatus::out_of_domain);
}

// log_pos (the axes' log, at build and lookup) is std::log to rounding, and monotone.
TEST(BridgeTable, InlineLogIsLog) {
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> U(-20, 20);
  for (int n = 0; n < 200000; ++n) {
    const double v = std::exp(U(g)), want = std::log(v);
    ASSERT_LE(std::abs(detail::log_pos(v) - want), 4.5e-16 * std::max(1.0, std::abs(want))) << v;
  }
  for (double v : {1.0, 2.0, 0.5, std::sqrt(2.0), std::sqrt(0.5), 1e-300, 1e300, 3.0, 20.0, 2e4})
    EXPECT_NEAR(detail::log_pos(v), std::log(v), 4.5e-16 * std::max(1.0, std::abs(std::log(v))))
        << v;
  // Across the reduction's seams (powers of 2 times sqrt(1/2), subinterval edges) it never
  // decreases.
  for (double v0 :
       {std::sqrt(0.5), std::sqrt(2.0), 1.0, 1.0 + 1.0 / 128, 4 * std::sqrt(2.0), 0.75}) {
    double v = v0 * (1 - 1e-14), last = detail::log_pos(v);
    for (int k = 0; k < 400; ++k) {
      v = std::nextafter(v, 2 * v);
      const double l = detail::log_pos(v);
      EXPECT_GE(l, last) << v;
      last = l;
    }
  }
}

TEST(BridgeTable, OverlapIsTreatedAsContact) {
  const BridgeTable& t = scene_table();
  const BridgeValues c = t.lookup(1.5, 8.0, 0.0), o = t.lookup(1.5, 8.0, -1e-3);
  ASSERT_TRUE(c.exists);
  EXPECT_EQ(c.fstar, o.fstar);
  EXPECT_EQ(c.vstar, o.vstar);
  const auto ref = bridge::contact(1.5, 20, 8.0);
  EXPECT_LT(rel(c.fstar, ref.bridge.fstar), 1e-5);
}

// The interpolant is continuous across cell faces in r, u* and s: values on both sides of a
// face, 1e-12 apart, agree to ~1e-10 (they would differ by the interpolation error, ~1e-5,
// if neighbouring cells disagreed).
TEST(BridgeTable, ContinuousAcrossCellBoundaries) {
  const BridgeTable& t = scene_table();
  const detail::TableData& d = *t.data();
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  int faces = 0;
  auto same = [&](const BridgeValues& a, const BridgeValues& b) {
    ASSERT_TRUE(a.exists && b.exists);
    EXPECT_LT(rel(a.fstar, b.fstar), 1e-9);
    EXPECT_LT(rel(a.vstar, b.vstar), 1e-9);
    EXPECT_LT(rel(a.delta1_rad, b.delta1_rad), 1e-9);
    EXPECT_LT(rel(a.pi_rr, b.pi_rr), 1e-9);
    EXPECT_LT(rel(a.dstar_rupture, b.dstar_rupture), 1e-9);
  };
  for (int i = 1; i + 1 < d.ax_r.n; ++i)
    for (int j = 1; j + 1 < d.ax_u.n; ++j) {
      // Face x = x_i at a random y inside cell row j.
      const double y = d.ax_u.node(j) + U(g) * d.ax_u.h();
      const double x = d.ax_r.node(i), u = std::exp(y);
      const double r_lo = std::exp(x - 1e-12), r_hi = std::exp(x + 1e-12);
      if (t.in_domain(r_lo, u) && t.in_domain(r_hi, u)) {
        const double dd = U(g) * t.rupture_distance(r_lo, u);
        same(t.lookup(r_lo, u, dd), t.lookup(r_hi, u, dd));
        ++faces;
      }
      // Face y = y_j at a random x inside cell column i.
      const double x2 = d.ax_r.node(i) + U(g) * d.ax_r.h(), r2 = std::exp(x2);
      const double u_lo = std::exp(d.ax_u.node(j) - 1e-12), u_hi = std::exp(d.ax_u.node(j) + 1e-12);
      if (t.in_domain(r2, u_lo) && t.in_domain(r2, u_hi)) {
        const double dd = U(g) * t.rupture_distance(r2, u_lo);
        same(t.lookup(r2, u_lo, dd), t.lookup(r2, u_hi, dd));
        ++faces;
      }
    }
  // Faces in s (the branch variable): d* on both sides of s = k / (ns - 1).
  const double r = 1.4, u = 8.0, dr = t.rupture_distance(r, u);
  for (int k = 1; k + 1 < d.ns; ++k) {
    const double s = static_cast<double>(k) / (d.ns - 1);
    same(t.lookup(r, u, dr * (1 - (s - 1e-12) * (s - 1e-12))),
         t.lookup(r, u, dr * (1 - (s + 1e-12) * (s + 1e-12))));
    ++faces;
  }
  EXPECT_GT(faces, 40);
}

TEST(BridgeTable, OutOfDomainIsExplicit) {
  const BridgeTable& t = scene_table();
  auto expect_out = [&](double r, double u, const std::string& var, const std::string& range) {
    const BridgeValues v = t.lookup(r, u, 0.01);
    EXPECT_EQ(v.status, LookupStatus::out_of_domain) << r << " " << u;
    EXPECT_FALSE(v.exists);
    EXPECT_FALSE(t.in_domain(r, u));
    const auto msg = t.domain_error(r, u);
    ASSERT_TRUE(msg.has_value());
    EXPECT_NE(msg->find(var), std::string::npos) << *msg;
    EXPECT_NE(msg->find(range), std::string::npos) << *msg;
  };
  expect_out(1.5, 3.0, "ustar = 3", "[3.97260274, 11.91780822]");
  expect_out(1.5, 12.5, "ustar = 12.5", "11.91780822]");
  expect_out(2.5, 5.0, "r = 2.5", "[1, 1.25862069]");  // a pair at u* = 5 has R2 / rmin <= 1.2586
  expect_out(0.9, 8.0, "r = 0.9", "below 1");
  expect_out(NAN, 8.0, "r is NaN", "");
  expect_out(1.5, NAN, "ustar is NaN", "");
  EXPECT_EQ(t.lookup(1.5, 8.0, NAN).status, LookupStatus::out_of_domain);
  EXPECT_FALSE(t.domain_error(1.5, 8.0).has_value());
  EXPECT_EQ(t.rupture_distance(2.5, 5.0), 0.0);
  // An empty table answers out_of_domain everywhere.
  const BridgeTable empty;
  EXPECT_EQ(empty.lookup(1.5, 8.0, 0.0).status, LookupStatus::out_of_domain);
  EXPECT_TRUE(empty.domain_error(1.5, 8.0).has_value());
}

TEST(BridgeTable, BoundaryPointsHaveBridges) {
  const BridgeTable& t = scene_table();
  const double umin = t.ustar_min(), umax = t.ustar_max();
  for (auto [r, u] : std::vector<std::pair<double, double>>{
           {1, umin}, {1, umax}, {3, umax}, {2, 2 * umin}, {1.7, 1.7 * umin}}) {
    const BridgeValues v = t.lookup(r, u, 0.5 * t.rupture_distance(r, u));
    EXPECT_TRUE(v.exists) << r << " " << u;
    const auto ref = bridge::at_distance(r, 20, u, 0.5 * t.rupture_distance(r, u));
    EXPECT_LT(rel(v.fstar, ref.bridge.fstar), 1e-4);
  }
}

TEST(BridgeTable, DeterministicForAnyThreadCount) {
  const auto a = BridgeTable::build(paper_scene(1e-3), 1);
  const auto b = BridgeTable::build(paper_scene(1e-3), 2);
  const auto c = BridgeTable::build(paper_scene(1e-3), 3);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->data()->values, b->data()->values);
  EXPECT_EQ(a->data()->values, c->data()->values);
  EXPECT_EQ(a->data()->log_rupture, b->data()->log_rupture);
  EXPECT_EQ(a->stats().max_rel_err, b->stats().max_rel_err);
  EXPECT_EQ(a->stats().threads, 1);
  EXPECT_EQ(b->stats().threads, 2);
}

TEST(BridgeTable, RefinesWithTheTarget) {
  const auto coarse = BridgeTable::build(paper_scene(1e-2), 2);
  ASSERT_TRUE(coarse);
  EXPECT_LT(coarse->nodes(), scene_table().nodes());
  EXPECT_LE(coarse->stats().max_rel_err, 1e-2);
  const AccuracyReport a = measure_accuracy(*coarse, 300, 9, 2);
  EXPECT_LE(a.max_rel_err_f, 1e-2);
  EXPECT_LE(a.max_rel_err_v, 1e-2);
  // The coarse table really is less accurate (the accuracy check can fail).
  EXPECT_GT(a.max_rel_err_v, measure_accuracy(scene_table(), 300, 9, 2).max_rel_err_v);
}

TEST(BridgeTable, BuildRejectsInvalidSpec) {
  TableSpec s = paper_scene();
  s.rmax_m = -1;
  InputError e;
  EXPECT_FALSE(BridgeTable::build(s, 1, {}, &e).has_value());
  EXPECT_EQ(e.field, "rmax_m");
}

TEST(BridgeTable, ProgressIsMonotoneAndEnds) {
  std::vector<double> seen;
  const auto t = BridgeTable::build(paper_scene(1e-2), 2, [&](double f) { seen.push_back(f); });
  ASSERT_TRUE(t);
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(BridgeTable, SuctionPathCoversEachSuction) {
  TableSpec s = paper_scene(1e-3);
  s.suctions_pa = {10e3, 40e3};  // u* in [1.99, 5.96] and [7.95, 23.8]
  const auto t = BridgeTable::build(s, 2);
  ASSERT_TRUE(t);
  EXPECT_TRUE(t->in_domain(1.2, 2.5));
  EXPECT_TRUE(t->in_domain(2.8, 23.0));
  EXPECT_FALSE(t->in_domain(2.9, 23.0));  // r <= 23 / 7.945 = 2.895
  EXPECT_FALSE(t->in_domain(1.0, 7.0));  // between the two ranges
  const auto msg = t->domain_error(1.0, 7.0);
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find(" U "), std::string::npos) << *msg;
  for (auto [r, u] : std::vector<std::pair<double, double>>{{1.2, 2.5}, {2.8, 23.0}, {1.5, 12.0}}) {
    const double d = 0.4 * t->rupture_distance(r, u);
    const auto ref = bridge::at_distance(r, 20, u, d);
    EXPECT_LT(rel(t->lookup(r, u, d).fstar, ref.bridge.fstar), 1e-3);
  }
}

TEST(BridgeTable, MonodisperseScene) {
  TableSpec s = paper_scene(1e-3);
  s.rmax_m = s.rmin_m;
  const auto t = BridgeTable::build(s, 2);
  ASSERT_TRUE(t);
  const double u = t->ustar_min();
  EXPECT_TRUE(t->in_domain(1.0, u));
  EXPECT_FALSE(t->in_domain(1.01, u));
  const double d = 0.5 * t->rupture_distance(1.0, u);
  const auto ref = bridge::at_distance(1.0, 20, u, d);
  EXPECT_LT(rel(t->lookup(1.0, u, d).fstar, ref.bridge.fstar), 1e-3);
}

TEST(BridgeTable, BlanketCoversThePapersBox) {
  TableSpec s = paper_scene(1e-2);
  s.blanket = true;
  const auto t = BridgeTable::build(s, 2);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->ustar_min(), 0.0);
  EXPECT_LE(t->stats().max_rel_err, 0.5e-2);  // refined to its target like a scene table
  // u*max: the contact bridge's mean filling angle reaches 1 degree there (for the r that
  // holds on longest, r = Dmax/Dmin) and is below 1 degree for every other r.
  const double theta = 20 * std::numbers::pi / 180, one = std::numbers::pi / 180;
  const double m3 = detail::contact_mean_filling_angle(3.0, theta, t->ustar_max());
  EXPECT_NEAR(m3 / one, 1.0, 1e-6);
  EXPECT_LT(detail::contact_mean_filling_angle(1.0, theta, t->ustar_max()), one);
  EXPECT_TRUE(t->in_domain(1.0, 0.0));
  EXPECT_TRUE(t->in_domain(3.0, t->ustar_max()));
  EXPECT_TRUE(t->lookup(2.0, 0.0, 0.05).exists);
  EXPECT_FALSE(t->in_domain(1.0, t->ustar_max() * 1.01));
  EXPECT_FALSE(t->in_domain(3.1, 1.0));
}

}  // namespace
}  // namespace pendular::tables
