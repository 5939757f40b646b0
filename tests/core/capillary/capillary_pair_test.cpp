#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "bridge/branch.h"
#include "fixtures.h"
#include "capillary/capillary_pair.h"

namespace pendular::capillary {
namespace {

using test::kGamma;
using test::kRmax;
using test::kRmin;
using test::kSuction;
using test::kTheta;
using test::scene_table;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// The force of capillary_pair against 2 pi gamma R2 F* of a direct Laplace-Young solve at the same
// (r, u*, d*), for unequal and equal pairs, from contact (and overlap) to near rupture.
TEST(CapillaryPair, TwoSphereForceMatchesDirectSolve) {
  const CapillaryParams p = test::params(MeniscusMode::all_admissible);
  const struct { double r1_m, r2_m; } pairs[] = {
      {kRmin, kRmax}, {kRmax, kRmin}, {0.02e-3, 0.02e-3}, {0.03e-3, 0.041e-3}, {kRmin, kRmin}, {kRmax, kRmax}};
  int checked = 0;
  double worst = 0;  // max relative error / bound, reported
  for (const auto& pr : pairs) {
    const double big = std::max(pr.r1_m, pr.r2_m), small = std::min(pr.r1_m, pr.r2_m);
    const double r = big / small, ustar = kSuction * big / kGamma;
    const double drupt = bridge::rupture(r, kTheta, ustar).dstar_rupture;
    ASSERT_GT(drupt, 0);
    for (double frac : {-0.01, 0.0, 0.2, 0.6, 0.95}) {
      const double gap_m = frac * drupt * big;
      Meniscus m;
      const CapillaryResult res = capillary_pair(p, pr.r1_m, pr.r2_m, gap_m, gap_m <= 0, m);
      ASSERT_EQ(res.status, CapillaryStatus::bridge) << pr.r1_m << " " << pr.r2_m << " " << frac;
      const auto ref = bridge::at_distance(r, kTheta, ustar, std::max(frac, 0.0) * drupt);
      ASSERT_EQ(ref.status, bridge::Status::ok);
      const double f_ref_n = 2 * std::numbers::pi * kGamma * big * ref.bridge.fstar;
      const double bound = scene_table().lookup(r, ustar, 0).error_bound;
      EXPECT_GT(bound, 0);
      EXPECT_LE(rel(res.force_n, f_ref_n), bound)
          << "R1 " << pr.r1_m << " R2 " << pr.r2_m << " d*/d*_rupt " << frac;
      worst = std::max(worst, rel(res.force_n, f_ref_n) / bound);
      EXPECT_LE(rel(m.fstar, ref.bridge.fstar), bound + 1e-6);  // + float storage
      EXPECT_TRUE(m.present);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 30);
  std::cout << "max |F - F_direct| / F_direct = " << worst << " x error_bound ("
            << scene_table().stats().max_rel_err << ")\n";
}

TEST(CapillaryPair, OverlapTakesTheContactValue) {
  const CapillaryParams p = test::params(MeniscusMode::contacts_only);
  Meniscus a, b;
  const double fa = capillary_pair(p, 0.02e-3, 0.03e-3, 0.0, true, a).force_n;
  const double fb = capillary_pair(p, 0.02e-3, 0.03e-3, -1e-7, true, b).force_n;
  EXPECT_GT(fa, 0);
  EXPECT_EQ(fa, fb);
  EXPECT_EQ(a.fstar, b.fstar);
}

// One pair through approach -> contact -> separation -> beyond rupture -> back within rupture
// distance -> re-contact, in every mode.
TEST(CapillaryPair, LifeCyclePerMode) {
  const double r1 = 0.02e-3, r2 = 0.035e-3;
  const double drupt = scene_table().rupture_distance(r2 / r1, kSuction * r2 / kGamma);
  ASSERT_GT(drupt, 0);
  struct Step {
    const char* name;
    double gap_m;
  };
  const std::vector<Step> path = {{"approach", 0.5 * drupt * r2}, {"contact", -1e-8},
                                  {"separated", 0.5 * drupt * r2}, {"beyond rupture", 1.5 * drupt * r2},
                                  {"within again", 0.5 * drupt * r2}, {"re-contact", 0.0}};
  struct Expect {
    MeniscusMode mode;
    std::vector<bool> present;
    std::vector<MeniscusEvent> events;
  };
  using E = MeniscusEvent;
  const std::vector<Expect> cases = {
      {MeniscusMode::dry, {0, 0, 0, 0, 0, 0}, {E::none, E::none, E::none, E::none, E::none, E::none}},
      {MeniscusMode::contacts_only,
       {0, 1, 0, 0, 0, 1},
       {E::none, E::formed, E::ruptured, E::none, E::none, E::formed}},
      {MeniscusMode::contacts_then_stretched,
       {0, 1, 1, 0, 0, 1},
       {E::none, E::formed, E::none, E::ruptured, E::none, E::formed}},
      {MeniscusMode::all_admissible,
       {1, 1, 1, 0, 1, 1},
       {E::formed, E::none, E::none, E::ruptured, E::formed, E::none}},
  };
  for (const Expect& c : cases) {
    const CapillaryParams p = test::params(c.mode);
    Meniscus m;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const CapillaryResult res = capillary_pair(p, r1, r2, path[k].gap_m, path[k].gap_m <= 0, m);
      SCOPED_TRACE(std::string(to_string(c.mode)) + " at " + path[k].name);
      EXPECT_NE(res.status, CapillaryStatus::out_of_domain);
      EXPECT_EQ(m.present, c.present[k]);
      EXPECT_EQ(res.status == CapillaryStatus::bridge, c.present[k]);
      EXPECT_EQ(res.event, c.events[k]);
      if (c.present[k]) {
        // The force is the table's at this distance, whatever the history: lookup_force's F*
        // (the step's own question), and the full lookup's to rounding.
        const double d = std::max(path[k].gap_m, 0.0) / r2;
        const auto f = scene_table().lookup_force(r2 / r1, kSuction * r2 / kGamma, d);
        EXPECT_EQ(res.force_n, bridge::force_n(f.fstar, r2, kGamma));
        const auto v = scene_table().lookup(r2 / r1, kSuction * r2 / kGamma, d);
        EXPECT_NEAR(res.force_n, 2 * std::numbers::pi * kGamma * r2 * v.fstar, 1e-14 * res.force_n);  // 10x the ~1e-15 contract
        EXPECT_EQ(m.fstar, static_cast<float>(f.fstar));
        EXPECT_GT(res.force_n, 0);
      } else {
        EXPECT_EQ(res.force_n, 0.0);
        EXPECT_EQ(m.fstar, 0.0f);
      }
    }
  }
}

TEST(CapillaryPair, StretchedBridgeIsWeakerThanAtContact) {
  // Contact bridges at constant suction carry the largest force of the stable branch (Fig. 4):
  // a stretched meniscus must pull less, and the state's F* follows it.
  const CapillaryParams p = test::params();
  Meniscus m;
  const double f0 = capillary_pair(p, 0.02e-3, 0.02e-3, 0.0, true, m).force_n;
  const float fstar0 = m.fstar;
  const double f1 = capillary_pair(p, 0.02e-3, 0.02e-3, 0.5e-6, false, m).force_n;
  EXPECT_LT(f1, f0);
  EXPECT_LT(m.fstar, fstar0);
  EXPECT_TRUE(m.present);
}

TEST(CapillaryPair, OutOfDomainPairIsAnErrorNamingThePair) {
  const double big_m = 0.1e-3;  // larger than the table's rmax 0.0435 mm
  for (MeniscusMode mode : {MeniscusMode::contacts_only, MeniscusMode::contacts_then_stretched,
                            MeniscusMode::all_admissible}) {
    const CapillaryParams p = test::params(mode);
    Meniscus m;
    m.present = true;  // a state the error must leave untouched
    m.fstar = 0.5f;
    const CapillaryResult res = capillary_pair(p, 0.02e-3, big_m, -1e-9, true, m);
    EXPECT_EQ(res.status, CapillaryStatus::out_of_domain) << to_string(mode);
    EXPECT_EQ(res.force_n, 0.0);
    EXPECT_TRUE(m.present);
    EXPECT_EQ(m.fstar, 0.5f);
  }
  const std::string e = pair_domain_error(test::params(), 0.02e-3, big_m, 17u, 42u);
  EXPECT_NE(e.find("particles 17, 42"), std::string::npos) << e;
  EXPECT_NE(e.find("R1 = 2e-05 m"), std::string::npos) << e;
  EXPECT_NE(e.find("R2 = 0.0001 m"), std::string::npos) << e;
  EXPECT_NE(e.find("u* in [3.97260274"), std::string::npos) << e;  // the covered range
  EXPECT_NE(e.find("r in [1, 3"), std::string::npos) << e;
  // Small radius below rmin: r too large for u*.
  const std::string e2 = pair_domain_error(test::params(), 0.01e-3, 0.03e-3);
  EXPECT_FALSE(e2.empty());
  // Covered pairs: no error.
  EXPECT_TRUE(pair_domain_error(test::params(), kRmin, kRmax).empty());
  EXPECT_TRUE(pair_domain_error(test::params(), kRmax, kRmax).empty());
  // A dry scene never looks anything up.
  Meniscus m;
  EXPECT_EQ(capillary_pair(test::params(MeniscusMode::dry), 0.02e-3, big_m, -1e-9, true, m).status,
            CapillaryStatus::none);
}

TEST(CapillaryPair, CheckRadiiFindsTheUncoveredPair) {
  const CapillaryParams p = test::params();
  const std::vector<double> ok = {kRmin, 0.02e-3, 0.03e-3, kRmax};
  EXPECT_FALSE(check_radii(p, ok).has_value());
  const std::vector<double> too_small = {0.014e-3, 0.02e-3, 0.03e-3};
  ASSERT_TRUE(check_radii(p, too_small).has_value());
  EXPECT_NE(check_radii(p, too_small)->find("R1 = 1.4e-05 m"), std::string::npos) << *check_radii(p, too_small);
  const std::vector<double> too_big = {0.02e-3, 0.05e-3};
  EXPECT_TRUE(check_radii(p, too_big).has_value());
  EXPECT_FALSE(check_radii(test::params(MeniscusMode::dry), too_big).has_value());
}

// A pair whose contact bridge is not admissible (delta1 would exceed 90 - theta: r = 10 at
// u* = 0.72) holds no meniscus in any mode: status no_admissible_bridge (not an error, not a
// silent none), zero force, the state cleared; stretched to where the stable bridge is admissible,
// all_admissible gives it one, as the solver does.
TEST(CapillaryPair, NoAdmissibleBridgeHoldsNoMeniscus) {
  const double r1 = test::kWideRmin, r2 = test::kWideRmax;
  const double ustar = test::kWideSuction * r2 / kGamma;
  ASSERT_EQ(bridge::contact(r2 / r1, kTheta, ustar).status, bridge::Status::no_bridge);
  for (MeniscusMode mode : {MeniscusMode::contacts_only, MeniscusMode::contacts_then_stretched,
                            MeniscusMode::all_admissible}) {
    SCOPED_TRACE(to_string(mode));
    const CapillaryParams p = test::wide_params(mode);
    ASSERT_FALSE(validate(p).has_value());
    Meniscus m;
    CapillaryResult res = capillary_pair(p, r1, r2, -1e-9, true, m);
    EXPECT_EQ(res.status, CapillaryStatus::no_admissible_bridge);
    EXPECT_EQ(res.force_n, 0.0);
    EXPECT_FALSE(m.present);
    EXPECT_EQ(res.event, MeniscusEvent::none);
    // A state left from before (another suction, say) is cleared, and says so.
    m.present = true;
    m.fstar = 1;
    res = capillary_pair(p, r1, r2, -1e-9, true, m);
    EXPECT_EQ(res.status, CapillaryStatus::no_admissible_bridge);
    EXPECT_FALSE(m.present);
    EXPECT_EQ(m.fstar, 0.0f);
    EXPECT_EQ(res.event, MeniscusEvent::ruptured);
  }
  const double dr = bridge::rupture(r2 / r1, kTheta, ustar).dstar_rupture;
  const auto far = bridge::at_distance(r2 / r1, kTheta, ustar, 0.9 * dr);
  ASSERT_EQ(far.status, bridge::Status::ok);
  Meniscus m;
  const CapillaryResult res = capillary_pair(test::wide_params(MeniscusMode::all_admissible), r1, r2,
                                             0.9 * dr * r2, false, m);
  ASSERT_EQ(res.status, CapillaryStatus::bridge);
  EXPECT_NEAR(res.force_n / (2 * std::numbers::pi * kGamma * r2 * far.bridge.fstar), 1.0, 1e-4);
  // Equal spheres of the same scene always have their contact bridge.
  Meniscus e;
  EXPECT_EQ(capillary_pair(test::wide_params(MeniscusMode::contacts_only), r1, r1, 0.0, true, e).status,
            CapillaryStatus::bridge);
}

}  // namespace
}  // namespace pendular::capillary
