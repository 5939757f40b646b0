// solve(): invariants, exact solutions, independent check, convergence of the reference scheme,
// and the hard cases of the issue (each a named test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "bridge/bridge.h"
#include "contract.h"
#include "exact.h"

using namespace pendular::bridge;
using pendular::bridge::testing::within_contract;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

SolveOptions arclength_opts() {
  SolveOptions o;
  o.method = Method::arclength;
  o.rel_tol = 1e-15;
  return o;
}

const SolveOptions kArc = arclength_opts();

SolveOptions reference_opts(double dz, double stop_factor = 1.00001) {
  SolveOptions o;
  o.method = Method::reference;
  o.dz = dz;
  o.stop_factor = stop_factor;
  return o;
}

bool all_finite(const BridgeState& b) {
  for (double x : {b.delta1_rad, b.delta2_rad, b.dstar, b.vstar, b.fstar, b.sstar, b.pi_rr, b.pi_zz,
                   b.estar, b.neck_radius, b.contact_radius1, b.contact_radius2, b.cap_area1,
                   b.cap_area2, b.zf})
    if (!std::isfinite(x)) return false;
  return true;
}

double rel(double a, double b, double abs_floor = 0) {
  return std::abs(a - b) / std::max(std::abs(b), abs_floor > 0 ? abs_floor : 1e-300);
}

struct Case {
  double r, theta_deg, ustar, delta1_deg;
};

}  // namespace

// ---------------------------------------------------------------- invariants

TEST(BridgeInvariants, Eq6FirstIntegralConstantAlongProfile) {
  // The profile's z comes from the quadrature of dz/dalpha; slopes are re-derived here by finite
  // differences of the sampled (z, zeta), so Eq. (6) holding tests the z integration.
  for (Case c : {Case{2, 20, 10, 20}, Case{1, 0, 0, 40}, Case{5, 45, 300, 5}}) {
    const auto p = profile(c.r, c.theta_deg, c.ustar, c.delta1_deg, 2001);
    ASSERT_EQ(p.size(), 2001u);
    const double C = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg).fstar;
    double worst = 0;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      // Second-order slope on the non-uniform grid.
      const double h1 = p[i].z - p[i - 1].z, h2 = p[i + 1].z - p[i].z;
      const double s = ((p[i + 1].zeta - p[i].zeta) * h1 * h1 + (p[i].zeta - p[i - 1].zeta) * h2 * h2) /
                       (h1 * h2 * (h1 + h2));
      const double lhs = p[i].zeta / std::sqrt(1 + s * s) + 0.5 * c.ustar * p[i].zeta * p[i].zeta;
      worst = std::max(worst, std::abs(lhs - C) / C);
    }
    EXPECT_LT(worst, 1e-5) << "r=" << c.r;
  }
}

TEST(BridgeInvariants, TraceOfOrientationTensorIsSurface) {
  for (Case c : {Case{1, 0, 0, 30}, Case{3, 60, 1e3, 3}, Case{10, 10, 1, 50}}) {
    for (const SolveOptions& o : {SolveOptions{}, reference_opts(2e-5), arclength_opts()}) {
      const BridgeState b = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg, o);
      ASSERT_TRUE(b.ok());
      EXPECT_NEAR(2 * b.pi_rr + b.pi_zz, b.sstar, 1e-12 * b.sstar) << to_string(o.method);
    }
  }
}

TEST(BridgeInvariants, EndSlopeMatchesContactAngleOnLargeSphere) {
  // Last profile point: zeta = sin(delta2) and slope = +1/tan(delta2 + theta); delta2 agrees with
  // the arc-length solver whose end is an event on the sphere (not Eq. 6).
  for (Case c : {Case{2, 30, 50, 15}, Case{4, 70, 0, 10}, Case{1.2, 5, 5000, 1}}) {
    const BridgeState b = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg);
    const auto p = profile(c.r, c.theta_deg, c.ustar, c.delta1_deg, 3);
    EXPECT_NEAR(p.back().zeta, std::sin(b.delta2_rad), 1e-14);
    EXPECT_NEAR(p.back().slope, 1 / std::tan(b.delta2_rad + c.theta_deg * kDeg), 1e-12);
    EXPECT_NEAR(p.back().z, b.zf, 1e-14);
    const BridgeState a = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg, arclength_opts());
    // The contract's bound on delta2 (both methods' bounds, conditioning included).
    const double bound = 2 * (error_bound(b, SolveOptions{}, Output::delta2) + error_bound(a, kArc, Output::delta2));
    EXPECT_LE(std::abs(b.delta2_rad - a.delta2_rad), bound) << pendular::testing::platform();
  }
}

TEST(BridgeInvariants, EqualSpheresGiveEqualAnglesAndSymmetricProfile) {
  for (Case c : {Case{1, 0, 0, 30}, Case{1, 40, 100, 20}, Case{1, 10, 2e4, 0.5}}) {
    const BridgeState b = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg);
    EXPECT_NEAR(b.delta2_rad, b.delta1_rad, 4e-16 * b.delta1_rad);
    const int n = 201;  // alpha from alpha0 to -alpha0: point i mirrors point n-1-i
    const auto p = profile(c.r, c.theta_deg, c.ustar, c.delta1_deg, n);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(p[i].zeta, p[n - 1 - i].zeta, 1e-13 * p[i].zeta);
      EXPECT_NEAR(p[i].z + p[n - 1 - i].z, b.zf, 1e-13 * b.zf);
    }
  }
}

// ------------------------------------------------------------ exact solutions

TEST(BridgeExact, ZeroSuctionProfileIsCatenoid) {
  // u* = 0: zeta = a cosh((z - z0)/a) with a = C (neck radius) and z0 the neck position.
  for (Case c : {Case{1, 0, 0, 30}, Case{3, 30, 0, 20}, Case{20, 0, 0, 60}, Case{2, 80, 0, 5}}) {
    const BridgeState b = solve(c.r, c.theta_deg, 0, c.delta1_deg);
    const double a = b.fstar;
    EXPECT_NEAR(b.neck_radius, a, 1e-16);
    const auto p = profile(c.r, c.theta_deg, 0, c.delta1_deg, 301, 1e-13);
    // z0: the point with alpha = 0 lies where zeta is smallest; z0 = z - a asinh(slope) for any point.
    const double z0 = p[0].z - a * std::asinh(p[0].slope);
    double worst = 0;
    for (const auto& q : p) worst = std::max(worst, std::abs(q.zeta - a * std::cosh((q.z - z0) / a)) / q.zeta);
    EXPECT_LT(worst, 1e-12) << "r=" << c.r << " theta=" << c.theta_deg;
  }
}

TEST(BridgeExact, NeckRadiusFromFirstIntegral) {
  // At the neck zeta' = 0, so C = zeta_n + u* zeta_n^2 / 2. The arc-length solver locates its neck
  // (psi = 0) by bisection on its own ODE solution, independently of that formula.
  for (Case c : {Case{1, 0, 0, 30}, Case{2, 20, 10, 20}, Case{5, 45, 1e3, 5}, Case{10, 0, 2e4, 1}}) {
    const BridgeState a = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg, arclength_opts());
    const double zn = a.neck_radius;
    // Both sides carry the arc-length neck's error: its contract, twice (as within_contract).
    const double arc_rel = 2 * contract_eps(a, kArc);
    EXPECT_NEAR(zn + 0.5 * c.ustar * zn * zn, a.fstar, arc_rel * a.fstar);
    const BridgeState f = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg);
    EXPECT_TRUE(within_contract(f, SolveOptions{}, a, &kArc));
  }
}

TEST(BridgeExact, NeckAtStartWhenTangentHorizontal) {
  // delta1 = 90 - theta: zeta0' = 0, the small contact line is the neck.
  const BridgeState b = solve(3, 30, 10, 60);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b.neck_radius, std::sin(60 * kDeg) / 3, 1e-15);
}

// ---------------------------------------------------------- independent check

TEST(BridgeIndependent, FastAgreesWithArcLengthOnGrid) {
  int n_phys = 0;
  for (double r : {1.0, 2.5, 10.0, 20.0})
    for (double th : {0.0, 30.0, 60.0, 89.0})
      for (double u : {0.0, 1.0, 100.0, 1e4})
        for (double fr : {1e-3, 0.05, 0.3, 0.7, 1.0}) {
          const double d1 = fr * (90 - th);
          const BridgeState f = solve(r, th, u, d1);
          ASSERT_TRUE(f.ok()) << r << " " << th << " " << u << " " << d1;
          ASSERT_TRUE(all_finite(f));
          if (!f.physical) continue;
          ++n_phys;
          const BridgeState a = solve(r, th, u, d1, arclength_opts());
          ASSERT_TRUE(a.ok());
          EXPECT_TRUE(within_contract(f, SolveOptions{}, a, &kArc)) << "r=" << r << " th=" << th << " u=" << u << " d1=" << d1;
        }
  EXPECT_GT(n_phys, 100);
}

// ------------------------------------------------------------ reference scheme

TEST(BridgeReference, ConvergesToFastAtFirstOrder) {
  // Steps dz = z_f/(N + 1/2) keep the fraction of the last (overshooting) step the same for all
  // three sizes, so the error is c * dz with one c and the observed order is clean. stop_factor = 1
  // removes the published 1.00001 bias (which would stall convergence at ~1e-5).
  for (Case c : {Case{2, 0, 0, 30}, Case{2, 20, 10, 20}, Case{1.5, 10, 1, 40}}) {
    const BridgeState f = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg);
    double prev_d = 0, prev_v = 0, prev_s = 0;
    for (double n : {1000.0, 3162.0, 10000.0}) {
      const double dz = f.zf / (n + 0.5);
      const BridgeState b = solve(c.r, c.theta_deg, c.ustar, c.delta1_deg, reference_opts(dz, 1.0));
      ASSERT_TRUE(b.ok());
      const double ed = std::abs(b.dstar - f.dstar), ev = rel(b.vstar, f.vstar), es = rel(b.sstar, f.sstar);
      if (prev_d > 0) {
        const double l = std::log(3.162);
        EXPECT_NEAR(std::log(prev_d / ed) / l, 1.0, 0.1);
        EXPECT_NEAR(std::log(prev_v / ev) / l, 1.0, 0.1);
        EXPECT_NEAR(std::log(prev_s / es) / l, 1.0, 0.1);
      }
      prev_d = ed;
      prev_v = ev;
      prev_s = es;
    }
  }
}

TEST(BridgeReference, PublishedStopRuleConvergesUntilItsBias) {
  // With the published stop rule the error still falls from dz = 2e-4 to 2e-5.
  const BridgeState f = solve(1.5, 10, 1, 40);
  const BridgeState c1 = solve(1.5, 10, 1, 40, reference_opts(2e-4));
  const BridgeState c2 = solve(1.5, 10, 1, 40, reference_opts(2e-5));
  EXPECT_LT(rel(c2.vstar, f.vstar), rel(c1.vstar, f.vstar));
  EXPECT_LT(rel(c2.vstar, f.vstar), 3e-4);
  EXPECT_GT(rel(c2.vstar, f.vstar), 1e-7);  // first-order scheme: not to 1e-7 at 2e-5
}

TEST(BridgeReference, SteepContactBridgeTakesSingleStepAndNegativeVolume) {
  // The failure mode: r = 1, theta = 0, u* = 2000 at contact (delta1 ~ 1.8deg). The first
  // Taylor step overshoots 1.00001 sin(delta2) and the scheme stops: V* < 0. fast is fine.
  const AtDistanceResult c = contact(1, 0, 2000);
  ASSERT_EQ(c.status, Status::ok);
  EXPECT_NEAR(c.bridge.delta1_deg(), 1.8, 0.01);
  const BridgeState ref = solve(1, 0, 2000, c.bridge.delta1_deg(), reference_opts(2e-6));
  ASSERT_TRUE(ref.ok());
  EXPECT_EQ(ref.work, 1);
  EXPECT_LT(ref.vstar, 0);
  EXPECT_FALSE(ref.physical);
  EXPECT_GT(c.bridge.vstar, 0);
  EXPECT_NEAR(c.bridge.dstar, 0, 1e-14);
}

TEST(BridgeReference, StepLimitInsteadOfHang) {
  SolveOptions o = reference_opts(1e-3);
  o.max_steps = 5;
  const BridgeState b = solve(2, 0, 0, 30, o);
  EXPECT_EQ(b.status, Status::step_limit);
  EXPECT_FALSE(b.message.empty());
}

// ---------------------------------------------------------------- delta2 roots

TEST(BridgeDelta2, TwoRootsPhysicalIsOnAscendingBranch) {
  // u* = 0, r = 1, delta1 = 90 - theta: C = cos(theta) = G(90 - theta) = G(90deg): two roots.
  const double th = 30 * kDeg;
  const Delta2Roots d = delta2_roots(th, 0, std::cos(th));
  ASSERT_EQ(d.count, 2);
  ASSERT_EQ(d.physical, 0);
  EXPECT_NEAR(d.roots_rad[0], std::numbers::pi / 2 - th, 1e-7);
  EXPECT_NEAR(d.roots_rad[1], std::numbers::pi / 2, 1e-7);
  // C between G(90deg) and max G: two roots, both beyond 90 - theta, none physical.
  const double u = 0.5, gmax_probe = delta2_residual(80 * kDeg, th, u, 0);  // G(80deg)
  const double g90 = delta2_residual(std::numbers::pi / 2, th, u, 0);
  ASSERT_GT(gmax_probe, g90);
  const Delta2Roots e = delta2_roots(th, u, 0.5 * (gmax_probe + g90));
  EXPECT_EQ(e.count, 2);
  EXPECT_EQ(e.physical, -1);
  EXPECT_GT(e.roots_rad[0], std::numbers::pi / 2 - th);
  EXPECT_LT(delta2_physical(th, u, 0.5 * (gmax_probe + g90)), 0);
}

TEST(BridgeDelta2, NoRootAboveMaximum) {
  const Delta2Roots d = delta2_roots(20 * kDeg, 10, 100.0);
  EXPECT_EQ(d.count, 0);
  EXPECT_EQ(d.physical, -1);
  EXPECT_LT(delta2_physical(20 * kDeg, 10, 100.0), 0);
}

TEST(BridgeDelta2, PhysicalRootSolvesEq6AndMatchesRootScan) {
  for (Case c : {Case{2, 20, 10, 20}, Case{20, 89, 2e4, 0.5}, Case{3, 60, 0, 30}}) {
    const double th = c.theta_deg * kDeg, d1 = c.delta1_deg * kDeg;
    const double C = force_constant(c.r, th, c.ustar, d1);
    const double d2 = delta2_physical(th, c.ustar, C);
    EXPECT_GT(d2, 0);
    EXPECT_LE(d2 + th, std::numbers::pi / 2);
    EXPECT_LT(std::abs(delta2_residual(d2, th, c.ustar, C)), 4e-16 * C);
    const Delta2Roots roots = delta2_roots(th, c.ustar, C);
    ASSERT_GE(roots.physical, 0);
    EXPECT_NEAR(roots.roots_rad[roots.physical], d2, 1e-12);
  }
}

// ----------------------------------------------------------------- hard cases

TEST(BridgeHardCases, VerticalStartingTangent) {
  // delta1 + theta -> 0: zeta0' = -1/tan(delta1) -> -inf. The arc-length reference loses accuracy
  // there (its contract grows as 1 / sin(delta1 + theta)); at u* = 0 the catenoid is exact.
  using pendular::bridge::testing::exact_catenoid;
  for (double d1 : {1e-3, 1e-5, 1e-7}) {
    for (double u : {0.0, 10.0, 2e4}) {
      const BridgeState f = solve(2, 0, u, d1);
      ASSERT_TRUE(f.ok());
      ASSERT_TRUE(all_finite(f));
      const BridgeState a = solve(2, 0, u, d1, arclength_opts());
      ASSERT_TRUE(a.ok());
      if (!f.physical) continue;
      EXPECT_TRUE(within_contract(f, SolveOptions{}, a, &kArc)) << "d1=" << d1 << " u=" << u;
      if (u == 0) {
        EXPECT_TRUE(within_contract(f, SolveOptions{}, exact_catenoid(2, 0, f.delta1_rad), nullptr)) << "d1=" << d1;
        EXPECT_TRUE(within_contract(a, kArc, exact_catenoid(2, 0, a.delta1_rad), nullptr)) << "d1=" << d1;
      }
    }
  }
}

TEST(BridgeExact, FastMeetsItsContractAgainstTheExactCatenoidOverTheDomain) {
  // u* = 0 over the whole validated (r, theta, delta1) domain, corners included: the only place
  // where an exact reference exists, and where the fast contract is checked without the
  // arc-length solver's own error in the bound.
  using pendular::bridge::testing::exact_catenoid;
  int n = 0;
  for (double r : {1.0, 1.7, 20.0, 300.0, 1000.0})
    for (double th : {0.0, 1e-3, 20.0, 60.0, 89.0, 89.9})
      for (double fr : {1e-9, 1e-6, 1e-3, 0.1, 0.5, 0.99, 0.999999, 1.0}) {
        const double d1 = fr * (90 - th);
        const BridgeState f = solve(r, th, 0, d1);
        ASSERT_TRUE(f.ok()) << f.message;
        EXPECT_TRUE(within_contract(f, SolveOptions{}, exact_catenoid(r, f.theta_rad, f.delta1_rad), nullptr));
        ++n;
      }
  EXPECT_EQ(n, 240);
}

TEST(BridgeHardCases, DeltaOneAtUpperLimit) {
  for (double th : {0.0, 45.0, 89.0}) {
    for (double r : {1.0, 3.0}) {
      const BridgeState f = solve(r, th, 10, 90 - th);
      ASSERT_TRUE(f.ok()) << f.message;
      ASSERT_TRUE(all_finite(f));
      if (r == 1.0) {
        EXPECT_NEAR(f.zf, 0, 1e-15);  // both ends at the neck: zero-length meniscus
        EXPECT_LT(f.dstar, 0);
        EXPECT_FALSE(f.physical);
      } else {
        const BridgeState a = solve(r, th, 10, 90 - th, arclength_opts());
        EXPECT_TRUE(within_contract(f, SolveOptions{}, a, &kArc));
      }
    }
  }
}

TEST(BridgeHardCases, HighSuctionTinySteepBridges) {
  for (double r : {1.0, 10.0}) {
    const AtDistanceResult c = contact(r, 0, 2e4);
    ASSERT_EQ(c.status, Status::ok) << c.message;
    EXPECT_LT(c.bridge.delta1_deg(), 5.0);
    const BridgeState a = solve(r, 0, 2e4, c.bridge.delta1_deg(), arclength_opts());
    EXPECT_TRUE(within_contract(c.bridge, SolveOptions{}, a, &kArc));
    EXPECT_GT(c.bridge.vstar, 0);
  }
}

TEST(BridgeHardCases, ContactAngle89) {
  for (double fr : {0.01, 0.5, 1.0}) {
    const BridgeState f = solve(3, 89, 100, fr * 1.0);
    ASSERT_TRUE(f.ok());
    ASSERT_TRUE(all_finite(f));
    const BridgeState a = solve(3, 89, 100, fr * 1.0, arclength_opts());
    EXPECT_TRUE(within_contract(f, SolveOptions{}, a, &kArc)) << fr;
  }
}

TEST(BridgeHardCases, RadiusRatio20) {
  const RuptureResult rup = rupture(20, 20, 50);
  ASSERT_EQ(rup.status, Status::ok);
  for (double d : {0.0, 0.5 * rup.dstar_rupture}) {
    const AtDistanceResult s = at_distance(20, 20, 50, d);
    ASSERT_EQ(s.status, Status::ok) << s.message;
    const BridgeState a = solve(20, 20, 50, s.bridge.delta1_deg(), arclength_opts());
    EXPECT_TRUE(within_contract(s.bridge, SolveOptions{}, a, &kArc));
    EXPECT_NEAR(s.bridge.dstar, d, 1e-14);
  }
}

TEST(BridgeHardCases, NearRuptureBranchesMerge) {
  const RuptureResult rup = rupture(2, 20, 10);
  ASSERT_EQ(rup.status, Status::ok);
  const double d = rup.dstar_rupture * (1 - 1e-10);
  const AtDistanceResult s = at_distance(2, 20, 10, d);
  ASSERT_EQ(s.status, Status::ok) << s.message;
  EXPECT_NEAR(s.bridge.dstar, d, 1e-14);
  EXPECT_NEAR(s.bridge.delta1_rad, rup.delta1_rupture_rad, 1e-4 * rup.delta1_rupture_rad);
  const BridgeState a = solve(2, 20, 10, s.bridge.delta1_deg(), arclength_opts());
  EXPECT_TRUE(within_contract(s.bridge, SolveOptions{}, a, &kArc));
}

TEST(BridgeHardCases, VolumesDownTo1e9) {
  const InverseResult inv = stable_bridge_with_volume(1, 0, 1e-9, 0.0);
  ASSERT_EQ(inv.status, Status::ok) << inv.message;
  EXPECT_NEAR(inv.bridge.vstar, 1e-9, 1e-19);
  const BridgeState a = solve(1, 0, inv.ustar, inv.bridge.delta1_deg(), arclength_opts());
  EXPECT_TRUE(within_contract(inv.bridge, SolveOptions{}, a, &kArc));
  // And a tiny bridge directly: V* ~ 1e-12, still positive, finite, correct.
  const BridgeState f = solve(5, 40, 1e3, 0.2);
  ASSERT_TRUE(f.ok());
  EXPECT_GT(f.vstar, 0);
  EXPECT_LT(f.vstar, 1e-9);
  const BridgeState g = solve(5, 40, 1e3, 0.2, arclength_opts());
  EXPECT_TRUE(within_contract(f, SolveOptions{}, g, &kArc));
}

TEST(BridgeHardCases, NonPhysicalConfigurationsFlagged) {
  const BridgeState b = solve(1, 0, 1e4, 20);  // far past contact: d* < 0, V* < 0
  ASSERT_TRUE(b.ok());
  EXPECT_LT(b.dstar, 0);
  EXPECT_FALSE(b.physical);
  const BridgeState c = solve(1, 0, 0, 30);
  EXPECT_TRUE(c.physical);
}

TEST(BridgeHardCases, NeverNaNOverExtremeGrid) {
  for (double r : {1.0, 1.0 + 1e-12, 20.0, 1000.0})
    for (double th : {0.0, 1e-9, 45.0, 89.999})
      for (double u : {0.0, 1e-12, 1e6})
        for (double fr : {1e-12, 1e-6, 0.5, 1.0}) {
          const BridgeState b = solve(r, th, u, fr * (90 - th));
          ASSERT_TRUE(b.status == Status::ok || b.status == Status::not_converged) << to_string(b.status);
          EXPECT_TRUE(all_finite(b)) << r << " " << th << " " << u << " " << fr;
        }
}

TEST(BridgeHardCases, FastToleranceIsAParameter) {
  SolveOptions loose;
  loose.rel_tol = 1e-4;
  const BridgeState a = solve(1, 0, 0, 1e-3, loose);
  const BridgeState b = solve(1, 0, 0, 1e-3);
  EXPECT_LE(a.work, b.work);
  EXPECT_TRUE(a.ok());
}
