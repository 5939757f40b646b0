// Two-sphere responses against the analytic linear-spring / Coulomb-slider solution.
#include <cmath>

#include <gtest/gtest.h>

#include "dem/law/law_eval.h"
#include "dem/measurements.h"
#include "dem/scene.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

constexpr double kR1 = 20e-6, kR2 = 30e-6;

Scene two_spheres(double overlap_m, SceneSettings s = testing::undamped_paper_settings()) {
  Particles p;
  const double c = 0.5e-3;
  p.add(c, c, c, kR1, 2650.0);
  p.add(c + kR1 + kR2 - overlap_m, c, c, kR2, 2650.0);
  return Scene(std::move(p), PeriodicCell::box(1e-3, 1e-3, 1e-3), s);
}

TEST(ContactLaw, PaperNormalStiffnessFollowsYoung) {
  LawParams p;
  const double kn = normal_stiffness_n_per_m(ContactLaw::linear, p, kR1, kR2, 1e-7);
  EXPECT_DOUBLE_EQ(kn, 2.0 * 50e6 * kR1 * kR2 / (kR1 + kR2));
  EXPECT_DOUBLE_EQ(tangential_stiffness_n_per_m(ContactLaw::linear, p, kR1, kR2, 1e-7), 0.5 * kn);
  EXPECT_DOUBLE_EQ(normal_force_n(ContactLaw::linear, p, kR1, kR2, 1e-7), kn * 1e-7);
}

TEST(TwoSpheres, NormalForceEqualsKnTimesOverlap) {
  const double overlap = 1e-7;
  Scene s = two_spheres(overlap);
  s.step(true);
  const double kn = 2.0 * 50e6 * kR1 * kR2 / (kR1 + kR2);
  const std::size_t a = s.index_of(0), b = s.index_of(1);
  EXPECT_NEAR(s.particles().fx[a], -kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR(s.particles().fx[b], kn * overlap, 1e-9 * kn * overlap);
  EXPECT_DOUBLE_EQ(s.particles().fy[a], 0.0);
  EXPECT_EQ(s.last_measure().contacts, 1);
}

TEST(TwoSpheres, NoForceWhenApart) {
  Scene s = two_spheres(-1e-7);
  s.step(true);
  EXPECT_EQ(s.last_measure().contacts, 0);
  EXPECT_EQ(s.particles().fx[0], 0.0);
}

// Sphere 2 slides at constant speed (both spheres kinematic: zero inverse mass and inertia):
// ft = ks v t up to mu fn, then stays at mu fn. A forced neighbour rebuild in the middle must not
// reset the spring.
TEST(TwoSpheres, TangentialSpringThenCoulombSlip) {
  const double overlap = 2e-7;
  Scene s = two_spheres(overlap);
  Particles& p = s.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    p.inv_mass[i] = 0.0;
    p.inv_inertia[i] = 0.0;
  }
  const std::size_t b = s.index_of(1);
  const double v = 1e-3;  // m/s along y
  p.vy[b] = v;
  const double kn = 2.0 * 50e6 * kR1 * kR2 / (kR1 + kR2), ks = 0.5 * kn;
  const double mu = std::tan(30.0 * std::acos(-1.0) / 180.0);
  const double dt = s.timestep_s();
  const double fn = kn * overlap;
  const int slip_step = static_cast<int>(mu * fn / (ks * v * dt));
  ASSERT_GT(slip_step, 50);
  for (int k = 1; k <= slip_step / 2; ++k) s.step(true);
  s.rebuild_neighbors();  // the spring must survive the rebuild
  for (int k = slip_step / 2 + 1; k <= slip_step - 5; ++k) {
    s.step(true);
  }
  const std::size_t a = s.index_of(0), bb = s.index_of(1);
  // Force on sphere 1 drags it along +y; expected ks * v * t (t = steps done before the last force
  // evaluation); the normal rotates by at most dy/d which is tiny.
  const double t = dt * (slip_step - 5);
  const double expected = ks * v * t;
  EXPECT_NEAR(p.fy[a], expected, 0.01 * expected);
  EXPECT_NEAR(p.fy[bb], -expected, 0.01 * expected);
  // Torque on each sphere r_k (n x ft): n = +x, ft on 1 = +y -> +z.
  EXPECT_NEAR(p.tz[a], kR1 * expected, 0.01 * kR1 * expected);
  EXPECT_NEAR(p.tz[bb], kR2 * expected, 0.01 * kR2 * expected);
  for (int k = 0; k < slip_step; ++k) s.step(true);
  // Decompose the force on sphere 1 with the current normal (sphere 2 has slid along y).
  const double nx = p.x[bb] - p.x[a], ny = p.y[bb] - p.y[a], nz = p.z[bb] - p.z[a];
  const double nl = std::sqrt(nx * nx + ny * ny + nz * nz);
  const double fdotn = (p.fx[a] * nx + p.fy[a] * ny + p.fz[a] * nz) / nl;
  const double fn_now = -fdotn;
  const double ft = std::sqrt(std::max(0.0, p.fx[a] * p.fx[a] + p.fy[a] * p.fy[a] + p.fz[a] * p.fz[a] - fdotn * fdotn));
  EXPECT_NEAR(ft, mu * fn_now, 1e-3 * mu * fn_now);
  EXPECT_NEAR(fn_now, fn, 0.05 * fn);
}

// Undamped elastic collision: kinetic energy after separation equals the initial one.
TEST(TwoSpheres, UndampedCollisionConservesEnergy) {
  for (double mu : {0.0, 0.577}) {
    SceneSettings set = testing::undamped_paper_settings();
    set.params.friction_coefficient = mu;
    set.timestep_s = 1e-9;  // ~750 steps per contact: leapfrog energy error O((w dt)^2) is tiny
    Scene s = two_spheres(-2e-7, set);
    Particles& p = s.particles();
    const std::size_t a = s.index_of(0), b = s.index_of(1);
    // Head-on plus some obliquity along y for the frictional case.
    p.vx[a] = 0.05;
    p.vx[b] = -0.05;
    p.vy[a] = mu > 0 ? 0.005 : 0.0;
    const double e0 = kinetic_energy_j(p);
    double max_elastic = 0.0;
    for (int k = 0; k < 20000; ++k) {
      s.step(true);
      max_elastic = std::max(max_elastic, s.last_measure().elastic_energy_j);
    }
    EXPECT_EQ(s.last_measure().contacts, 0) << "spheres should have separated";
    EXPECT_GT(max_elastic, 0.5 * e0) << "the collision should store most energy elastically";
    if (mu == 0.0) {
      EXPECT_NEAR(kinetic_energy_j(p), e0, 1e-3 * e0);
    } else {
      // Sliding dissipates, never creates, energy.
      EXPECT_LE(kinetic_energy_j(p), e0 * (1.0 + 1e-3));
      EXPECT_GT(kinetic_energy_j(p), 0.9 * e0);
    }
  }
}

TEST(TwoSpheres, CriticalTimestepIsPWaveEstimate) {
  Scene s = two_spheres(-1e-6);
  EXPECT_NEAR(s.critical_timestep_s(), kR1 * std::sqrt(2650.0 / 50e6), 1e-12 * kR1);
  EXPECT_DOUBLE_EQ(s.timestep_s(), 0.5 * s.critical_timestep_s());
}

// Peer law: viscous damping dissipates energy in a head-on collision.
TEST(TwoSpheres, PeerLawViscousDampingDissipates) {
  SceneSettings set = testing::undamped_paper_settings();
  set.law = ContactLaw::peer_linear;
  set.params.kn_n_per_m = 1450.0;
  set.params.gamma_n_per_s = 2e6;
  set.params.gamma_t_per_s = 1e6;
  set.timestep_s = 3e-8;
  Scene s = two_spheres(-2e-7, set);
  Particles& p = s.particles();
  p.vx[s.index_of(0)] = 0.05;
  p.vx[s.index_of(1)] = -0.05;
  const double e0 = kinetic_energy_j(p);
  for (int k = 0; k < 20000; ++k) s.step(false);
  EXPECT_LT(kinetic_energy_j(p), 0.9 * e0);
}

}  // namespace
}  // namespace pendular::dem
