// Love-Weber stress of configurations with a known answer.
#include <cmath>

#include <gtest/gtest.h>

#include "dem/measurements.h"
#include "dem/scene.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

constexpr double kR = 25e-6;

// Simple cubic lattice, spacing a = 2R - overlap along x and y and a' along z (so that z carries a
// different overlap): every particle has one contact per axis direction pair.
// sigma_kk = f_k a_k / (a_x a_y a_z), off-diagonals zero.
TEST(Stress, SimpleCubicLatticeMatchesClosedForm) {
  const double ox = 1e-7, oz = 3e-7;
  const double ax = 2 * kR - ox, az = 2 * kR - oz;
  const int n = 3;
  Particles p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.add((i + 0.5) * ax, (j + 0.5) * ax, (k + 0.5) * az, kR, 2650.0);
  SceneSettings set = testing::undamped_paper_settings();
  set.threads = 2;
  Scene s(std::move(p), PeriodicCell::box(n * ax, n * ax, n * az), set);
  s.step(true);
  const double kn = 50e6 * kR;
  const Eigen::Matrix3d sigma = total_stress_pa(s);
  const double sxx = kn * ox * ax / (ax * ax * az), szz = kn * oz * az / (ax * ax * az);
  EXPECT_NEAR(sigma(0, 0), sxx, 1e-9 * sxx);
  EXPECT_NEAR(sigma(1, 1), sxx, 1e-9 * sxx);
  EXPECT_NEAR(sigma(2, 2), szz, 1e-9 * szz);
  EXPECT_NEAR(sigma(0, 1), 0.0, 1e-9 * sxx);
  EXPECT_NEAR(sigma(1, 2), 0.0, 1e-9 * sxx);
  EXPECT_EQ(s.last_measure().contacts, 3 * n * n * n);
  EXPECT_DOUBLE_EQ(coordination_number(s), 6.0);
  // The lattice is in equilibrium: every net force vanishes.
  EXPECT_LT(unbalanced_force_ratio(s), 1e-9);
  // Per force type: all of it is contact stress, none capillary.
  EXPECT_EQ(stress_pa(s, ForceType::kCapillary).norm(), 0.0);
  EXPECT_NEAR((stress_pa(s, ForceType::kContact) - sigma).norm(), 0.0, 1e-12 * sxx);
  // Affine stiffness per axis: sum kn l_k^2 over contacts along k / V... (servo gain input).
  EXPECT_NEAR(s.last_measure().affine_stiffness_n_m[0], n * n * n * kn * ax * ax, 1e-9 * n * n * n * kn * ax * ax);
}

TEST(Stress, PorosityOfLatticeIsOneMinusSphereFraction) {
  Particles p;
  const double a = 2 * kR + 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) p.add((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, kR, 2650.0);
  Scene s(std::move(p), PeriodicCell::box(3 * a, 3 * a, 3 * a), testing::undamped_paper_settings());
  const double expected = 1.0 - 4.0 / 3.0 * std::acos(-1.0) * kR * kR * kR / (a * a * a);
  EXPECT_NEAR(porosity(s), expected, 1e-12);
}

}  // namespace
}  // namespace pendular::dem
