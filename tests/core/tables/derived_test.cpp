#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bridge/solve.h"
#include "tables/derived.h"

namespace pendular::tables {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

BridgeValues values_of(const bridge::BridgeState& s) {
  BridgeValues v;
  v.status = LookupStatus::bridge;
  v.exists = true;
  v.fstar = s.fstar;
  v.vstar = s.vstar;
  v.delta1_rad = s.delta1_rad;
  v.delta2_rad = s.delta2_rad;
  v.sstar = s.sstar;
  v.pi_rr = s.pi_rr;
  v.pi_zz = s.pi_zz;
  return v;
}

// Fed a solver's own values, the derived E* is the solver's Eq. (12) to a few ulps of its largest
// term, and the neck radius the solver's minimum of zeta wherever the profile has an interior neck.
TEST(TableDerived, MatchTheSolversEnergyAndNeck) {
  const struct {
    double r, theta_deg, ustar, delta1_deg;
  } cases[] = {{1, 0, 0.5, 20}, {2, 20, 1.37, 15}, {10, 40, 13.7, 8}, {3.4, 60, 0, 12}, {1, 80, 5, 3}};
  for (const auto& c : cases) {
    SCOPED_TRACE(testing::Message() << "r " << c.r << " theta " << c.theta_deg << " u* " << c.ustar
                                    << " delta1 " << c.delta1_deg);
    const auto s = bridge::solve(c.r, c.theta_deg, c.ustar, c.delta1_deg);
    ASSERT_EQ(s.status, bridge::Status::ok);
    const double theta = c.theta_deg * M_PI / 180;
    const double e = free_energy_star(c.r, theta, c.ustar, values_of(s));
    const double scale = std::abs(c.ustar * s.vstar) + s.sstar + 2 * M_PI * (s.cap_area1 + s.cap_area2);
    EXPECT_NEAR(e, s.estar, 64 * kEps * scale);
    const double neck = neck_radius_star(c.ustar, s.fstar);
    // The root of Eq. (6) at zeta' = 0; the solver's minimum equals it when the neck is interior and
    // is never below it otherwise.
    EXPECT_NEAR(neck + 0.5 * c.ustar * neck * neck, s.fstar, 8 * kEps * s.fstar);
    EXPECT_GE(s.neck_radius, neck * (1 - 1e-12));
  }
}

// The stable forms keep full relative accuracy where the direct ones cancel.
TEST(TableDerived, NoCancellationAtSmallFillingAnglesOrSuctions) {
  BridgeValues v;
  v.exists = true;
  v.delta1_rad = v.delta2_rad = 1e-6;
  // E* of a bridge with no volume and no area is the wetted-cap term alone:
  // -2 pi cos(theta) (2 sin^2(d/2)) (1 / r^2 + 1), i.e. -2 pi (d^2 / 2)(2) at r = 1, theta = 0.
  const double d = 1e-6, exact = -2 * M_PI * (d * d / 2 - d * d * d * d / 24) * 2;
  EXPECT_NEAR(free_energy_star(1, 0, 0, v), exact, 8 * kEps * std::abs(exact));
  // u* F* = 1e-20: (sqrt(1 + 2 u F) - 1) / u would give 0; the root form gives F (1 - u F / 2).
  EXPECT_NEAR(neck_radius_star(1e-20, 1.0), 1.0, 4 * kEps);
  EXPECT_EQ(neck_radius_star(0, 0.25), 0.25);
}

}  // namespace
}  // namespace pendular::tables
