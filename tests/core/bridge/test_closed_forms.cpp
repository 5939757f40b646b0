// Closed-form force models and compare() (paper Section 2.4, Appendix 3).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bridge/bridge.h"

using namespace pendular::bridge;

TEST(BridgeClosedForms, PitoisLimitsAndValue) {
  EXPECT_DOUBLE_EQ(pitois_fstar(10, 1e-3, 0), std::cos(10 * std::numbers::pi / 180));
  // V* = pi d^2 * 1.5 -> 1 - 1/sqrt(4) = 0.5.
  EXPECT_NEAR(pitois_fstar(0, 1.5 * std::numbers::pi * 0.01, 0.1), 0.5, 1e-15);
  EXPECT_GT(pitois_fstar(0, 1e-3, 0.01), pitois_fstar(0, 1e-3, 0.02));
}

TEST(BridgeClosedForms, RichefeuLimitsAndValue) {
  EXPECT_NEAR(richefeu_fstar(4, 0, 1e-3, 0), 0.5, 1e-15);
  // exponent: r d / (0.9 sqrt(V(1+r)/2)) = 1 for r = 1, V = 0.81 d^2... pick d = 0.09, V = 0.01.
  EXPECT_NEAR(richefeu_fstar(1, 0, 0.01, 0.09), std::exp(-1.0), 1e-15);
}

TEST(BridgeClosedForms, WillettCoefficientsAtUnitVolume) {
  // V/R^3 = 1 (ln V = 0) and theta = 0 leave only the constant coefficients:
  // F* (1+r)/2 = exp(-0.44507 - 1.9222 exp(1.268 ln S+ - 0.010703 ln^2 S+)).
  const double r = 1, vstar = 1.0;  // (1+r)^3/8 = 1
  const double d = 0.4;              // S+ = (d/2) sqrt(2/(V(1+r))) = 0.2
  const double l = std::log(0.2);
  const double expect = std::exp(-0.44507 - 1.9222 * std::exp(1.268 * l - 0.010703 * l * l));
  EXPECT_NEAR(willett_fstar(r, 0, vstar, d), expect, 1e-15);
  EXPECT_NEAR(willett_fstar_paper_eq26(r, 0, vstar, d / 2), expect, 1e-15);
  EXPECT_NEAR(willett_fstar(r, 0, vstar, 0), std::exp(-0.44507), 1e-15);
}

TEST(BridgeClosedForms, WillettAgreesWithLaplaceYoungInsideItsRange) {
  // Contact and small separations, the regime the fit was built for: within 3%.
  for (auto [r, th, v, d] : {std::tuple{1.0, 0.0, 1e-4, 0.0}, {1.0, 0.0, 1e-4, 0.005},
                             {3.0, 20.0, 1e-4, 0.005}, {3.0, 20.0, 2e-3, 0.02}}) {
    const CompareResult c = compare(r, th, v, d);
    ASSERT_EQ(c.status, Status::ok) << c.message;
    EXPECT_TRUE(c.models[2].in_validity_range);
    EXPECT_LT(std::abs(c.models[2].rel_err), 0.03) << r << " " << v << " " << d;
  }
}

TEST(BridgeClosedForms, PitoisDegradesForPolydisperse) {
  // The paper's Fig. 5c: Eq. (13) is inadequate for r = 3; fine for r = 1 at small volume.
  const CompareResult mono = compare(1, 10, 1e-4, 0.005);
  const CompareResult poly = compare(3, 10, 1e-4, 0.005);
  ASSERT_EQ(mono.status, Status::ok);
  ASSERT_EQ(poly.status, Status::ok);
  EXPECT_LT(std::abs(mono.models[0].rel_err), 0.1);
  EXPECT_GT(std::abs(poly.models[0].rel_err), 0.3);
  EXPECT_TRUE(mono.models[0].in_validity_range);
  EXPECT_FALSE(poly.models[0].in_validity_range);
}

TEST(BridgeCompare, InverseFindsTheRequestedVolumeAndDistance) {
  for (auto [r, th, v, d] : {std::tuple{1.0, 0.0, 1e-4, 0.0}, {2.0, 30.0, 1e-3, 0.02},
                             {5.0, 70.0, 1e-6, 1e-4}, {1.0, 0.0, 0.3, 0.1}}) {
    const InverseResult inv = stable_bridge_with_volume(r, th, v, d);
    ASSERT_EQ(inv.status, Status::ok) << inv.message;
    EXPECT_NEAR(inv.bridge.vstar, v, 1e-10 * v);
    EXPECT_NEAR(inv.bridge.dstar, d, 1e-14);
    EXPECT_GE(inv.ustar, 0);
    // It is the stable one: at_distance with that u* returns the same bridge.
    const AtDistanceResult s = at_distance(r, th, inv.ustar, d);
    EXPECT_NEAR(s.bridge.delta1_rad, inv.bridge.delta1_rad, 1e-9 * inv.bridge.delta1_rad);
  }
}

TEST(BridgeCompare, NoBridgeWhenVolumeTooLargeOrTooSmall) {
  const CompareResult big = compare(1, 0, 10, 0.1);
  EXPECT_EQ(big.status, Status::no_bridge);
  EXPECT_NE(big.message.find("exceeds the largest stable volume"), std::string::npos) << big.message;
  const CompareResult small = compare(1, 0, 1e-9, 0.01);
  EXPECT_EQ(small.status, Status::no_bridge);
  EXPECT_NE(small.message.find("below the smallest stable volume"), std::string::npos) << small.message;
}

TEST(BridgeCompare, ReportsAllThreeModels) {
  const CompareResult c = compare(2, 20, 1e-3, 0.01);
  ASSERT_EQ(c.status, Status::ok);
  EXPECT_EQ(c.models[0].model, "pitois");
  EXPECT_EQ(c.models[1].model, "richefeu");
  EXPECT_EQ(c.models[2].model, "willett");
  for (const auto& m : c.models) {
    EXPECT_TRUE(std::isfinite(m.rel_err));
    EXPECT_FALSE(m.validity.empty());
    EXPECT_NEAR(m.rel_err, (m.fstar - c.bridge.fstar) / c.bridge.fstar, 1e-15);
  }
}
