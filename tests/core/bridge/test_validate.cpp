// Input validation: every bad input returns an error naming the field and its allowed range.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bridge/bridge.h"

using namespace pendular::bridge;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST(BridgeValidate, ThetaMessageNamesFieldAndRange) {
  const auto e = validate_theta_deg(95);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "theta_deg");
  EXPECT_EQ(e->message, "theta_deg must be in [0, 90), got 95");
  EXPECT_FALSE(validate_theta_deg(0).has_value());
  EXPECT_FALSE(validate_theta_deg(89.999).has_value());
  EXPECT_TRUE(validate_theta_deg(90).has_value());
  EXPECT_TRUE(validate_theta_deg(-1e-12).has_value());
}

TEST(BridgeValidate, NonFiniteRejectedForEveryField) {
  for (double bad : {kNaN, kInf, -kInf}) {
    EXPECT_EQ(validate_r(bad)->field, "r");
    EXPECT_EQ(validate_theta_deg(bad)->field, "theta_deg");
    EXPECT_EQ(validate_ustar(bad)->field, "ustar");
    EXPECT_EQ(validate_delta1_deg(bad, 10)->field, "delta1_deg");
    EXPECT_EQ(validate_dstar(bad)->field, "dstar");
    EXPECT_EQ(validate_vstar(bad)->field, "vstar");
  }
  EXPECT_NE(validate_r(kNaN)->message.find("got nan"), std::string::npos);
}

TEST(BridgeValidate, RangesAtTheirBoundaries) {
  EXPECT_TRUE(validate_r(0.999).has_value());
  EXPECT_FALSE(validate_r(1).has_value());
  EXPECT_TRUE(validate_ustar(-1e-300).has_value());
  EXPECT_FALSE(validate_ustar(0).has_value());
  EXPECT_TRUE(validate_delta1_deg(0, 10).has_value());
  EXPECT_FALSE(validate_delta1_deg(80, 10).has_value());  // 90 - theta is allowed
  EXPECT_TRUE(validate_delta1_deg(80.0000001, 10).has_value());
  EXPECT_EQ(validate_delta1_deg(85, 10)->message, "delta1_deg must be in (0, 90 - theta_deg] = (0, 80], got 85");
  EXPECT_TRUE(validate_dstar(-1e-15).has_value());
  EXPECT_FALSE(validate_dstar(0).has_value());
  EXPECT_TRUE(validate_vstar(0).has_value());
  EXPECT_TRUE(validate_n(1).has_value());
  SolveOptions o;
  o.dz = 0;
  EXPECT_EQ(validate_options(o)->field, "dz");
  o = {};
  o.rel_tol = kNaN;
  EXPECT_EQ(validate_options(o)->field, "rel_tol");
}

TEST(BridgeValidate, SolveReturnsFieldErrorNotNaN) {
  const BridgeState b = solve(2, 30, 10, 70);  // delta1 > 90 - theta
  EXPECT_EQ(b.status, Status::invalid_input);
  EXPECT_EQ(b.field, "delta1_deg");
  EXPECT_EQ(solve(0.5, 0, 0, 10).field, "r");
  EXPECT_EQ(solve(1, 0, -1, 10).field, "ustar");
  EXPECT_EQ(solve(1, kNaN, 0, 10).field, "theta_deg");
}

TEST(BridgeValidate, BranchAndCompareCallsReturnFieldErrors) {
  EXPECT_EQ(rupture(1, 90, 0).field, "theta_deg");
  EXPECT_EQ(rupture(1, 90, 0).status, Status::invalid_input);
  EXPECT_EQ(at_distance(1, 0, 0, -0.1).field, "dstar");
  EXPECT_EQ(contact(1, 0, kInf).field, "ustar");
  EXPECT_EQ(sweep(1, 0, 0, 1).field, "n");
  EXPECT_EQ(compare(1, 0, -1, 0.1).field, "vstar");
  EXPECT_EQ(compare(0, 0, 1e-3, 0.1).field, "r");
  EXPECT_EQ(stable_bridge_with_volume(1, 0, 1e-3, kNaN).field, "dstar");
}
