// BridgeState::physical: V* > 0 and d* >= -tol with tol = 64 eps (zf + (1 - cos delta1)/r +
// 1 - cos delta2) (state.h). Contact bridges solved for d* = 0 come back a few ulps of those terms
// on either side of 0: every one of them must be physical, and a real overlap must not be.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bridge/bridge.h"

namespace pendular::bridge {
namespace {

double terms(const BridgeState& b) {
  return b.zf + (1 - std::cos(b.delta1_rad)) / b.r + (1 - std::cos(b.delta2_rad));
}

TEST(BridgePhysical, EveryContactBridgeOfAGridIsPhysical) {
  int bridges = 0, negative = 0;
  for (double r : {1.0, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0})
    for (double theta : {0.0, 10.0, 20.0, 40.0, 60.0, 80.0, 85.0})
      for (double ustar : {0.0, 1e-3, 0.1, 1.0, 4.0, 12.0, 100.0, 1e3, 2e4}) {
        const AtDistanceResult c = contact(r, theta, ustar);
        if (c.status != Status::ok) continue;  // no admissible contact bridge (large r, small u*)
        ++bridges;
        const BridgeState& b = c.bridge;
        negative += b.dstar < 0;
        EXPECT_TRUE(b.physical) << "r " << r << " theta " << theta << " u* " << ustar << " d* " << b.dstar;
        EXPECT_GT(b.vstar, 0);
        // The tolerance is what the flag uses: the residual is inside it, with room.
        EXPECT_LE(std::abs(b.dstar), 64 * std::numeric_limits<double>::epsilon() * terms(b));
      }
  EXPECT_GT(bridges, 400);
  // The test means something only if rounding does give negative distances: it does, about half
  // the time (before the tolerance, those bridges were reported non-physical).
  EXPECT_GT(negative, bridges / 10);
}

TEST(BridgePhysical, DimensionalContactsOfASampleArePhysical) {
  // Pairs of the paper's size distribution (R in [0.0145, 0.0435] mm) at 20 kPa, theta = 20 deg,
  // as `pendular bridge at --r1 --r2 --suction 20kPa --theta 20 --distance 0m` asks for them.
  int n = 0;
  for (double r1 = 0.0145e-3; r1 <= 0.0435e-3; r1 += 0.0029e-3)
    for (double r2 = r1; r2 <= 0.0435e-3; r2 += 0.0031e-3) {
      const double ustar = 20e3 * r2 / 0.073;
      const AtDistanceResult c = contact(r2 / r1, 20, ustar);
      ASSERT_EQ(c.status, Status::ok);
      EXPECT_TRUE(c.bridge.physical) << r1 << " " << r2 << " d* " << c.bridge.dstar;
      ++n;
    }
  EXPECT_GT(n, 40);
}

TEST(BridgePhysical, RealOverlapIsNotPhysical) {
  // Past contact on the stable branch (larger delta1) the spheres overlap: d* < 0 by far more than
  // rounding, and the flag says so.
  const AtDistanceResult c = contact(1.5, 20, 8.0);
  ASSERT_EQ(c.status, Status::ok);
  const BridgeState past = solve(1.5, 20, 8.0, c.bridge.delta1_deg() * 1.2);
  ASSERT_TRUE(past.ok());
  EXPECT_LT(past.dstar, -1e-6);
  EXPECT_FALSE(past.physical);
}

}  // namespace
}  // namespace pendular::bridge
