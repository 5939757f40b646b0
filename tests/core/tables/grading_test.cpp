// Tables for any grading (issue 13): wide radius ratios, any contact angle and suction build; where
// a reachable (r, u*) has no admissible bridge (delta1 would exceed 90 deg - theta) the table says
// so (no_admissible_bridge, distinct from out_of_domain); everywhere it answers a bridge it meets
// its accuracy target against core/bridge's solver.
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

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TableSpec scene(double theta, double rmin, double rmax, double suction, double acc) {
  TableSpec s;
  s.theta_deg = theta;
  s.rmin_m = rmin;
  s.rmax_m = rmax;
  s.suctions_pa = {suction};
  s.rel_accuracy = acc;
  return s;
}

struct SpotCheck {
  int bridges = 0, no_admissible = 0, mismatches = 0;
  double max_err = 0;
};

// Random points of the table's domain (log r, log u* uniform over the covered triangle, d*
// uniform below the solver's rupture distance), the table against bridge::at_distance. Where the
// two disagree on existence, the solver's (continued) bridge must sit at the admissibility
// boundary: |delta1 - (90 deg - theta)| within `band` (the interpolated delta1's error decides
// there).
SpotCheck spot_check(const BridgeTable& t, int n, unsigned seed, double band_rad) {
  const detail::TableData& d = *t.data();
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0, 1);
  SpotCheck out;
  const double theta = t.spec().theta_deg, top = std::numbers::pi / 2 - d.theta_rad;
  for (int k = 0; k < n; ++k) {
    double r = 1, u = 0;
    do {
      r = d.ax_r.unmap(d.ax_r.lo + U(g) * (d.ax_r.hi - d.ax_r.lo));
      u = d.ax_u.unmap(d.ax_u.lo + U(g) * (d.ax_u.hi - d.ax_u.lo));
    } while (!t.in_domain(r, u));
    const detail::Column cont = detail::compute_column(r, d.theta_rad, u, {0.0});
    EXPECT_TRUE(cont.ok) << r << " " << u;
    const double dst = U(g) * cont.dstar_rupture;
    const BridgeValues v = t.lookup(r, u, dst);
    EXPECT_NE(v.status, LookupStatus::out_of_domain) << r << " " << u;
    const bridge::AtDistanceResult ref = bridge::at_distance(r, theta, u, dst);
    out.no_admissible += v.status == LookupStatus::no_admissible_bridge;
    if (dst > 0.999 * v.dstar_rupture) continue;  // the interpolated rupture decides there
    const bool ref_ok = ref.status == bridge::Status::ok;
    if (ref_ok != v.exists) {
      ++out.mismatches;
      // The continued bridge at that distance: its delta1 is at the admissible end.
      const double s = std::sqrt(std::max(0.0, 1 - dst / cont.dstar_rupture));
      const detail::Column at = detail::compute_column(r, d.theta_rad, u, {s});
      EXPECT_TRUE(at.ok);
      if (!at.ok) continue;
      EXPECT_LE(std::abs(at.values[0][detail::kDelta1] - top), band_rad)
          << "r " << r << " u* " << u << " d* " << dst << " table " << to_string(v.status);
      continue;
    }
    if (!ref_ok) continue;
    ++out.bridges;
    out.max_err = std::max({out.max_err, rel(v.fstar, ref.bridge.fstar), rel(v.vstar, ref.bridge.vstar)});
  }
  return out;
}

// The issue's reproduction: theta = 20 deg, R in [0.01, 0.1] mm, 10 kPa failed with "the stable
// branch does not reach contact at r = 10, u* = 1.37", a node no pair of the scene reaches.
TEST(TableGrading, IssueReproductionBuilds) {
  const TableSpec s = scene(20, 0.01e-3, 0.1e-3, 10e3, 1e-4);
  InputError e;
  BuildFailure why = BuildFailure::solver;
  const auto t = BridgeTable::build(s, 2, {}, &e, &why);
  ASSERT_TRUE(t) << e.message;
  EXPECT_EQ(why, BuildFailure::none);
  EXPECT_LE(t->stats().max_rel_err, 0.5e-4);
  // r = 10 is reached only by the largest pair: u* = u_c Rmax / gamma.
  const double umax = 10e3 * 0.1e-3 / 0.073;
  EXPECT_FALSE(t->in_domain(10, 1.37));
  const BridgeValues v = t->lookup(10, umax, 0.0);
  ASSERT_EQ(v.status, LookupStatus::bridge);
  const auto ref = bridge::contact(10, 20, umax);
  ASSERT_EQ(ref.status, bridge::Status::ok);
  EXPECT_LT(rel(v.fstar, ref.bridge.fstar), 1e-4);
  const SpotCheck c = spot_check(*t, 150, 1, 1e-3);
  EXPECT_GT(c.bridges, 100);
  EXPECT_LE(c.max_err, 1e-4);
}

// Low suction, wide grading: pairs of large r at small u* have no admissible contact bridge.
TEST(TableGrading, RegionWithoutAdmissibleBridgeIsPartOfTheTable) {
  const TableSpec s = scene(20, 1e-6, 20e-6, 1e3, 1e-4);  // u* in [0.0137, 0.274], r <= 20
  const auto t = BridgeTable::build(s, 2);
  ASSERT_TRUE(t);
  EXPECT_GT(t->stats().continued_columns, 0u);
  EXPECT_GT(t->stats().mixed_cells + t->stats().masked_cells, 0);
  const double umax = 1e3 * 20e-6 / 0.073;
  // The largest pair (r = 20): the solver has no contact bridge (its branch ends at delta1 =
  // 90 - theta at a distance > 0); the table says so, and says it is covered.
  EXPECT_EQ(bridge::contact(20, 20, umax).status, bridge::Status::no_bridge);
  const BridgeValues at20 = t->lookup(20, umax, 0.0);
  EXPECT_EQ(at20.status, LookupStatus::no_admissible_bridge);
  EXPECT_FALSE(at20.exists);
  EXPECT_GT(at20.dstar_rupture, 0.0);
  EXPECT_TRUE(t->in_domain(20, umax));
  EXPECT_FALSE(t->domain_error(20, umax).has_value());
  EXPECT_FALSE(t->contact_admissible(20, umax));
  EXPECT_EQ(t->lookup_force(20, umax, 0.0).status, LookupStatus::no_admissible_bridge);
  // ... distinct from out of domain: r = 20 at a u* no pair with r = 20 reaches.
  EXPECT_EQ(t->lookup(20, 0.1, 0.0).status, LookupStatus::out_of_domain);
  // Equal spheres always have one.
  EXPECT_TRUE(t->contact_admissible(1.0, umax));
  EXPECT_EQ(t->lookup(1.0, umax, 0.0).status, LookupStatus::bridge);
  // Stretched far enough, the r = 20 pair has an admissible stable bridge (delta1 below the end):
  // the table answers it (all_admissible menisci), as the solver does.
  const double dr = bridge::rupture(20, 20, umax).dstar_rupture;
  const auto far = bridge::at_distance(20, 20, umax, 0.9 * dr);
  ASSERT_EQ(far.status, bridge::Status::ok);
  const BridgeValues vf = t->lookup(20, umax, 0.9 * dr);
  ASSERT_EQ(vf.status, LookupStatus::bridge);
  EXPECT_LT(rel(vf.fstar, far.bridge.fstar), 1e-4);
  EXPECT_LT(rel(vf.vstar, far.bridge.vstar), 1e-4);
  const SpotCheck c = spot_check(*t, 200, 2, 1e-3);
  EXPECT_GT(c.no_admissible, 10);
  EXPECT_GT(c.bridges, 100);
  EXPECT_LE(c.max_err, 1e-4);
}

// Random scenes over the issue's domain: theta in [0, 85] deg, Dmax/Dmin in [1, 20], R in
// [1, 500] um, suctions in [100 Pa, 10 MPa] (log-uniform). Each either builds and meets its target
// at spot checks, or is refused as INVALID_ARGUMENT because u* = u_c Rmax / gamma exceeds the
// solver's tested 2e4 (the limit named). The longer sweep is bench/tables (--gradings).
TEST(TableGrading, RandomScenesBuildAndMeetTheirTarget) {
  std::mt19937_64 g(2024);
  std::uniform_real_distribution<double> U(0, 1);
  int built = 0, refused = 0;
  for (int k = 0; k < 10; ++k) {
    const double theta = 85 * U(g), q = std::exp(std::log(20.0) * U(g));
    const double rmin = 1e-6 * std::exp(std::log(500.0 / q) * U(g));
    const double suction = 100 * std::exp(std::log(1e5) * U(g));
    const TableSpec s = scene(theta, rmin, rmin * q, suction, 1e-3);
    if (suction * s.rmax_m / 0.073 > 2e4) {
      const auto e = validate(s);
      ASSERT_TRUE(e.has_value());
      EXPECT_EQ(e->field, "suctions_pa");
      EXPECT_NE(e->message.find("2e4"), std::string::npos) << e->message;
      ++refused;
      continue;
    }
    InputError e;
    const auto t = BridgeTable::build(s, 2, {}, &e);
    ASSERT_TRUE(t) << "theta " << theta << " q " << q << " rmin " << rmin << " u_c " << suction << ": "
                   << e.message;
    EXPECT_LE(t->stats().max_rel_err, 0.5e-3);
    const SpotCheck c = spot_check(*t, 40, 10 + k, 1e-2);
    EXPECT_LE(c.max_err, 1e-3) << "theta " << theta << " q " << q << " rmin " << rmin << " u_c " << suction;
    ++built;
  }
  EXPECT_GE(built, 7);
  EXPECT_EQ(built + refused, 10);
}

// The extremes of the domain: ratio 20 exactly, theta 0 and 85 deg, the smallest and largest
// suctions and radii the solver's u* range allows.
TEST(TableGrading, CornersOfTheDomainBuild) {
  for (double theta : {0.0, 85.0})
    for (auto [rmin, suction] : std::vector<std::pair<double, double>>{{1e-6, 100}, {1e-6, 1e7}, {25e-6, 100}, {25e-6, 2.9e3}}) {
      const TableSpec s = scene(theta, rmin, 20 * rmin, suction, 1e-3);
      ASSERT_FALSE(validate(s).has_value()) << validate(s)->message;
      InputError e;
      const auto t = BridgeTable::build(s, 2, {}, &e);
      ASSERT_TRUE(t) << theta << " " << rmin << " " << suction << ": " << e.message;
      EXPECT_LE(t->stats().max_rel_err, 0.5e-3);
    }
}

TEST(TableGrading, MissedTargetFailsAndSaysSo) {
  // With no refinement round allowed the pilot grid cannot reach 1e-6: the build must fail, not
  // return a table that misses its target.
  InputError e;
  BuildFailure why = BuildFailure::none;
  const auto t = BridgeTable::build_limited(scene(20, 0.01e-3, 0.1e-3, 10e3, 1e-6), 2, {}, &e, &why, 0);
  EXPECT_FALSE(t.has_value());
  EXPECT_EQ(why, BuildFailure::target_not_met);
  EXPECT_EQ(e.field, "rel_accuracy");
  EXPECT_NE(e.message.find("not reached"), std::string::npos) << e.message;
  // An invalid spec says which field.
  TableSpec bad = scene(20, 0.01e-3, 0.3e-3, 10e3, 1e-4);  // ratio 30
  EXPECT_FALSE(BridgeTable::build(bad, 1, {}, &e, &why).has_value());
  EXPECT_EQ(why, BuildFailure::invalid_input);
  EXPECT_EQ(e.field, "rmax_m");
}

// Blanket tables (the paper's box r in [1, Dmax/Dmin], u* in [0, u*max]) meet their target too,
// including where the box holds pairs without an admissible contact bridge.
TEST(TableGrading, BlanketMeetsItsTarget) {
  TableSpec s = scene(20, 0.029e-3, 0.087e-3, 10e3, 1e-3);
  s.blanket = true;
  const auto t = BridgeTable::build(s, 2);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->ustar_min(), 0.0);
  EXPECT_LE(t->stats().max_rel_err, 0.5e-3);
  const AccuracyReport a = measure_accuracy(*t, 300, 4, 2);
  EXPECT_GT(a.points, 250);
  EXPECT_LE(a.max_rel_err_f, 1e-3);
  EXPECT_LE(a.max_rel_err_v, 1e-3);
  TableSpec wide = scene(40, 0.01e-3, 0.1e-3, 10e3, 1e-3);
  wide.blanket = true;
  const auto w = BridgeTable::build(wide, 2);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->lookup(10, 0.0, 0.0).status, LookupStatus::no_admissible_bridge);
  EXPECT_EQ(bridge::contact(10, 40, 0.0).status, bridge::Status::no_bridge);
  const SpotCheck c = spot_check(*w, 150, 5, 1e-2);
  EXPECT_GT(c.no_admissible, 0);
  EXPECT_LE(c.max_err, 1e-3);
}

}  // namespace
}  // namespace pendular::tables
