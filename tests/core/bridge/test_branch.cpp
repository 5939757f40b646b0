// Configurations, stability, rupture, at_distance, contact, sweep (paper Section 2.2).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bridge/bridge.h"

using namespace pendular::bridge;

namespace {
constexpr double kDeg = std::numbers::pi / 180;

// The unstable bridge at distance d: bisection on the rising branch (0, delta1_rupt) of d*(delta1),
// written here independently of branch.cpp.
BridgeState unstable_at(double r, double th, double u, double d, double d1_rupt) {
  double lo = 1e-9 * d1_rupt, hi = d1_rupt;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    if (solve_rad(r, th * kDeg, u, m).dstar < d) lo = m; else hi = m;
  }
  return solve_rad(r, th * kDeg, u, 0.5 * (lo + hi));
}
}  // namespace

TEST(BridgeBranch, RuptureIsTheMaximumOfDistance) {
  for (auto [r, th, u] : {std::tuple{1.0, 0.0, 0.0}, {2.0, 20.0, 10.0}, {3.0, 20.0, 100.0},
                          {1.0, 0.0, 1e4}, {10.0, 80.0, 1e4}}) {
    const RuptureResult rup = rupture(r, th, u);
    ASSERT_EQ(rup.status, Status::ok);
    EXPECT_TRUE(rup.bridge.physical);
    const double d1 = rup.delta1_rupture_rad;
    for (double f : {1 - 1e-4, 1 + 1e-4, 0.5, 1.5}) {
      if (d1 * f + th * kDeg > std::numbers::pi / 2) continue;
      EXPECT_LE(solve_rad(r, th * kDeg, u, d1 * f).dstar, rup.dstar_rupture) << r << " " << th << " " << u;
    }
    // A fine sweep never exceeds it.
    const SweepResult s = sweep(r, th, u, 400);
    for (const auto& p : s.points) EXPECT_LE(p.bridge.dstar, rup.dstar_rupture * (1 + 1e-14));
  }
}

TEST(BridgeBranch, StableBranchHasLargerVolumeAndLowerEnergy) {
  for (auto [r, th, u] : {std::tuple{2.0, 20.0, 10.0}, {2.0, 20.0, 100.0}, {1.0, 0.0, 0.0}}) {
    const RuptureResult rup = rupture(r, th, u);
    ASSERT_EQ(rup.status, Status::ok);
    for (double f : {0.2, 0.6, 0.95}) {
      const double d = f * rup.dstar_rupture;
      const AtDistanceResult st = at_distance(r, th, u, d);
      ASSERT_EQ(st.status, Status::ok);
      const BridgeState un = unstable_at(r, th, u, d, rup.delta1_rupture_rad);
      EXPECT_NEAR(un.dstar, d, 1e-12);
      EXPECT_GT(st.bridge.vstar, un.vstar);
      EXPECT_GT(st.bridge.delta1_rad, un.delta1_rad);
      EXPECT_LT(st.bridge.estar, un.estar) << "r=" << r << " u=" << u << " d=" << d;
    }
  }
}

TEST(BridgeBranch, AtDistanceHitsTheDistance) {
  const RuptureResult rup = rupture(3, 45, 30);
  for (double f : {0.0, 0.1, 0.5, 0.999}) {
    const AtDistanceResult s = at_distance(3, 45, 30, f * rup.dstar_rupture);
    ASSERT_EQ(s.status, Status::ok) << s.message;
    EXPECT_NEAR(s.bridge.dstar, f * rup.dstar_rupture, 1e-14);
    EXPECT_GE(s.bridge.delta1_rad, rup.delta1_rupture_rad);
  }
}

TEST(BridgeBranch, BeyondRuptureSaysSo) {
  const RuptureResult rup = rupture(2, 20, 10);
  const AtDistanceResult s = at_distance(2, 20, 10, rup.dstar_rupture * 1.001);
  EXPECT_EQ(s.status, Status::no_bridge);
  EXPECT_NE(s.message.find("no bridge: beyond rupture at d*_rupt = "), std::string::npos) << s.message;
  EXPECT_NEAR(s.dstar_rupture, rup.dstar_rupture, 1e-15);
}

TEST(BridgeBranch, ContactIsOnStableBranchAtZeroDistance) {
  for (auto [r, th, u] : {std::tuple{1.0, 0.0, 0.0}, {1.0, 0.0, 2000.0}, {5.0, 60.0, 1e3}, {20.0, 0.0, 2e4}}) {
    const AtDistanceResult c = contact(r, th, u);
    ASSERT_EQ(c.status, Status::ok) << c.message;
    EXPECT_NEAR(c.bridge.dstar, 0, 1e-14);
    EXPECT_GT(c.bridge.vstar, 0);
    EXPECT_GT(c.bridge.delta1_rad, rupture(r, th, u).delta1_rupture_rad);
  }
}

TEST(BridgeBranch, SweepLabelsAreConsistent) {
  const SweepResult s = sweep(2, 20, 10, 200);
  ASSERT_EQ(s.status, Status::ok);
  ASSERT_EQ(s.points.size(), 200u);
  int n_st = 0, n_un = 0, n_np = 0;
  for (const auto& p : s.points) {
    switch (p.label) {
      case Stability::stable:
        ++n_st;
        EXPECT_TRUE(p.bridge.physical);
        EXPECT_GE(p.bridge.delta1_rad, s.delta1_rupture_rad);
        break;
      case Stability::unstable:
        ++n_un;
        EXPECT_TRUE(p.bridge.physical);
        EXPECT_LT(p.bridge.delta1_rad, s.delta1_rupture_rad);
        break;
      case Stability::non_physical:
        ++n_np;
        EXPECT_TRUE(p.bridge.dstar < 0 || p.bridge.vstar <= 0);
        break;
      case Stability::no_solution: ADD_FAILURE() << "no solution in sweep"; break;
    }
  }
  EXPECT_GT(n_st, 0);
  EXPECT_GT(n_un, 0);
  EXPECT_GT(n_np, 0);
  EXPECT_STREQ(to_string(Stability::stable), "stable");
}

TEST(BridgeBranch, ZeroAndHugeSuctionHaveRupture) {
  const RuptureResult a = rupture(1, 0, 0);
  ASSERT_EQ(a.status, Status::ok);
  EXPECT_GT(a.delta1_rupture_rad, 10 * kDeg);  // a maximum at tens of degrees
  const RuptureResult b = rupture(1, 0, 2e4);
  ASSERT_EQ(b.status, Status::ok);
  EXPECT_LT(b.delta1_rupture_rad, 1 * kDeg);  // tiny, steep bridges
  EXPECT_LT(b.dstar_rupture, a.dstar_rupture);
}

TEST(BridgeBranch, ReferenceMethodUsableForBranches) {
  SolveOptions o;
  o.method = Method::reference;
  o.dz = 2e-5;
  const RuptureResult ref = rupture(2, 20, 10, o);
  const RuptureResult fst = rupture(2, 20, 10);
  ASSERT_EQ(ref.status, Status::ok);
  EXPECT_NEAR(ref.dstar_rupture, fst.dstar_rupture, 1e-4);
}
