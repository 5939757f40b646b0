#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "../capillary/fixtures.h"
#include "capillary/capillary_pair.h"
#include "wet/menisci_overlap.h"
#include "wet/saturation.h"

namespace pendular::wet {
namespace {

using namespace pendular::capillary;

constexpr double kDeg = std::numbers::pi / 180;

TEST(Saturation, HandBuiltCell) {
  EXPECT_DOUBLE_EQ(saturation(1.0, 10.0, 4.0), 1.0 / 6.0);
  EXPECT_EQ(saturation(0.0, 10.0, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(saturation(6.0, 10.0, 4.0), 1.0);  // saturated voids
  EXPECT_THROW(saturation(-1.0, 10.0, 4.0), std::invalid_argument);
  EXPECT_THROW(saturation(1.0, 4.0, 4.0), std::invalid_argument);  // no voids
  EXPECT_THROW(saturation(1.0, NAN, 4.0), std::invalid_argument);
  EXPECT_THROW(saturation(1.0, 10.0, -1.0), std::invalid_argument);
}

// Two touching spheres of radius R in a cubic cell of side 4R, with one contact meniscus:
// S_r = V_l / (64 R^3 - 8 pi R^3 / 3).
TEST(Saturation, TwoSpheresOneMeniscus) {
  const double r_m = 0.02e-3;
  const CapillaryParams p = capillary::test::params();
  const PairStar s = pair_star(p, r_m, r_m, 0.0);
  const tables::BridgeValues v = p.table->lookup(s.r, s.ustar, s.dstar);
  ASSERT_EQ(v.status, tables::LookupStatus::bridge);
  const double vl = bridge::volume_m3(v.vstar, r_m);
  const double cell = std::pow(4 * r_m, 3), solid = 2 * 4.0 / 3.0 * std::numbers::pi * std::pow(r_m, 3);
  const double sr = saturation(vl, cell, solid);
  EXPECT_DOUBLE_EQ(sr, v.vstar / (64 - 8 * std::numbers::pi / 3));
  EXPECT_GT(sr, 0);
  EXPECT_LT(sr, 0.01);  // a pendular amount of liquid
}

MeniscusCaps caps(std::uint32_t i, std::uint32_t j, Eigen::Vector3d u, double di_deg, double dj_deg) {
  return MeniscusCaps{i, j, u, di_deg * kDeg, dj_deg * kDeg};
}

// A chain 0 - 1 - 2 along x plus a branch 1 - 3 at 90 degrees to it. On particle 1 the caps
// toward 0 (axis -x), 2 (+x) and 3 (+y) are 90 or 180 degrees apart.
TEST(MenisciOverlap, HandBuiltConfigurations) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  // 40 + 40 < 90: isolated menisci everywhere.
  std::vector<MeniscusCaps> m = {caps(0, 1, x, 40, 40), caps(1, 2, x, 40, 40), caps(1, 3, y, 40, 40)};
  EXPECT_EQ(overlapping_menisci_fraction(4, m), 0.0);
  // Cap on 1 toward 3 grows to 50 deg: 50 + 40 = 90 exactly touches the +x cap (not an overlap).
  m[2].delta_i_rad = 50 * kDeg;
  EXPECT_EQ(overlapping_menisci_fraction(4, m), 0.0);
  m[2].delta_i_rad = 51 * kDeg;  // 91 > 90: particle 1 only
  EXPECT_DOUBLE_EQ(overlapping_menisci_fraction(4, m), 0.25);
  // The angle is taken between cap axes: on 2 the cap toward 1 has axis -x, the cap of a new
  // meniscus 2 - 4 (branch +x) axis +x, 180 deg apart, so even 85 + 40 deg caps do not overlap.
  m.push_back(caps(2, 4, x, 85, 85));
  EXPECT_DOUBLE_EQ(overlapping_menisci_fraction(5, m), 0.2);
  // Nearly parallel caps on particle 0: two menisci 0.5 deg apart with 0.3 deg caps overlap.
  const Eigen::Vector3d tilted(std::cos(0.5 * kDeg), std::sin(0.5 * kDeg), 0);
  std::vector<MeniscusCaps> n = {caps(0, 1, x, 0.3, 1), caps(0, 2, 3.0 * tilted, 0.3, 1)};
  EXPECT_DOUBLE_EQ(overlapping_menisci_fraction(3, n), 1.0 / 3.0);
  n[1].delta_i_rad = 0.19 * kDeg;  // 0.49 deg < 0.5 deg apart
  EXPECT_EQ(overlapping_menisci_fraction(3, n), 0.0);
  // A particle bridged to its own periodic image: both caps on it, 180 deg apart.
  std::vector<MeniscusCaps> self = {caps(0, 0, x, 60, 60)};
  EXPECT_EQ(overlapping_menisci_fraction(1, self), 0.0);
  EXPECT_EQ(overlapping_menisci_fraction(2, {}), 0.0);
}

// caps_of puts the small sphere's (larger) filling angle on whichever of i, j is smaller.
TEST(MenisciOverlap, CapsOfMapsFillingAnglesOntoParticles) {
  const CapillaryParams p = capillary::test::params();
  const PairStar s = pair_star(p, 0.03e-3, 0.015e-3, 0.0);
  const tables::BridgeValues v = p.table->lookup(s.r, s.ustar, s.dstar);
  ASSERT_EQ(v.status, tables::LookupStatus::bridge);
  ASSERT_GT(v.delta1_rad, v.delta2_rad);  // the small sphere is wetted over a wider angle
  const Eigen::Vector3d l(4.5e-5, 0, 0);
  const MeniscusCaps c = caps_of(7, 9, 0.03e-3, 0.015e-3, l, v.delta1_rad, v.delta2_rad);  // i is the LARGE sphere
  EXPECT_EQ(c.i, 7u);
  EXPECT_EQ(c.j, 9u);
  EXPECT_EQ(c.delta_i_rad, v.delta2_rad);
  EXPECT_EQ(c.delta_j_rad, v.delta1_rad);
  const MeniscusCaps d = caps_of(9, 7, 0.015e-3, 0.03e-3, -l, v.delta1_rad, v.delta2_rad);
  EXPECT_EQ(d.delta_i_rad, v.delta1_rad);
  EXPECT_EQ(d.delta_j_rad, v.delta2_rad);
}

TEST(MenisciOverlap, RejectsBadInput) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  std::vector<MeniscusCaps> bad_index = {caps(0, 5, x, 10, 10)};
  EXPECT_THROW(overlapping_menisci_fraction(3, bad_index), std::invalid_argument);
  std::vector<MeniscusCaps> zero = {caps(0, 1, Eigen::Vector3d::Zero(), 10, 10)};
  EXPECT_THROW(overlapping_menisci_fraction(3, zero), std::invalid_argument);
  std::vector<MeniscusCaps> angle = {caps(0, 1, x, 100, 10)};
  EXPECT_THROW(overlapping_menisci_fraction(3, angle), std::invalid_argument);
  EXPECT_THROW(overlapping_menisci_fraction(0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::wet
