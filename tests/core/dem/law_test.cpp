// Each new sub-model against its closed form: Hertz's normal impact of two spheres, Mindlin's
// tangential loading at a fixed overlap, and a rolling pair stopped by rolling resistance.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/law/law_eval.h"
#include "dem/measurements.h"
#include "dem/scene.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

constexpr double kR = 30e-6, kRho = 2650.0;

double mass(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * kRho; }

SceneSettings hertz_settings() {
  SceneSettings s = testing::undamped_paper_settings();
  s.law = ContactLaw::hertz_mindlin;
  s.params.young_pa = 50e6;
  s.params.poisson_ratio = 0.25;
  return s;
}

Scene pair(double gap_m, SceneSettings s, double r1 = kR, double r2 = kR) {
  Particles p;
  const double c = 0.5e-3;
  p.add(c, c, c, r1, kRho);
  p.add(c + r1 + r2 + gap_m, c, c, r2, kRho);
  return Scene(std::move(p), PeriodicCell::box(1e-3, 1e-3, 1e-3), s);
}

// Two equal spheres meeting head on at v0: Hertz's maximum overlap
//   delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5)
// and contact duration t_c = 2.9432 delta_max / v0 (2 sqrt(pi) Gamma(2/5) / (5 Gamma(9/10))), with
// m* = m/2, R* = R/2, E* = E / (2 (1 - nu^2)); no friction or damping, so the rebound is elastic.
TEST(HertzNormal, HeadOnImpactMatchesHertzTheory) {
  SceneSettings set = hertz_settings();
  set.params.friction_coefficient = 0.0;
  set.timestep_s = 2e-10;
  Scene s = pair(1e-8, set);
  Particles& p = s.particles();
  const double v0 = 0.1;
  p.vx[s.index_of(0)] = 0.5 * v0;
  p.vx[s.index_of(1)] = -0.5 * v0;
  const double e0 = kinetic_energy_j(p);
  const double ms = 0.5 * mass(kR), rs = 0.5 * kR, es = 50e6 / (2.0 * (1.0 - 0.25 * 0.25));
  const double dmax = std::pow(15.0 * ms * v0 * v0 / (16.0 * es * std::sqrt(rs)), 0.4);
  const double tc = 2.9432 * dmax / v0;
  double max_overlap = 0.0, t_in = -1.0, t_out = -1.0;
  for (int k = 0; k < 200000 && t_out < 0; ++k) {
    s.step(true);
    const std::size_t a = s.index_of(0), b = s.index_of(1);
    const double overlap = 2 * kR - std::abs(p.x[b] - p.x[a]);
    max_overlap = std::max(max_overlap, overlap);
    if (s.last_measure().contacts > 0 && t_in < 0) t_in = s.time_s();
    if (t_in >= 0 && s.last_measure().contacts == 0) t_out = s.time_s();
  }
  ASSERT_GT(t_out, 0) << "the spheres should have separated";
  EXPECT_NEAR(max_overlap, dmax, 0.005 * dmax);
  EXPECT_NEAR(t_out - t_in, tc, 0.01 * tc);
  EXPECT_NEAR(kinetic_energy_j(p), e0, 1e-3 * e0);  // elastic
}

TEST(HertzNormal, ForceAndStiffnessFollowTheClosedForm) {
  LawParams p;
  p.young_pa = 70e9;
  p.poisson_ratio = 0.3;
  const double r1 = 1e-3, r2 = 2e-3, d = 1e-6;
  const double rs = r1 * r2 / (r1 + r2), es = p.young_pa / (2 * (1 - p.poisson_ratio * p.poisson_ratio));
  const double fn = 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(d, 1.5);
  EXPECT_NEAR(normal_force_n(ContactLaw::hertz_mindlin, p, r1, r2, d), fn, 1e-13 * fn);
  EXPECT_NEAR(normal_stiffness_n_per_m(ContactLaw::hertz_mindlin, p, r1, r2, d), 1.5 * fn / d, 1e-13 * fn / d);
  const double gs = p.young_pa / (4 * (2 - p.poisson_ratio) * (1 + p.poisson_ratio));
  EXPECT_NEAR(tangential_stiffness_n_per_m(ContactLaw::hertz_mindlin, p, r1, r2, d), 8 * gs * std::sqrt(rs * d),
              1e-13 * 8 * gs * std::sqrt(rs * d));
  // The Rayleigh step of a sphere: pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
  const double g = p.young_pa / (2 * (1 + p.poisson_ratio)), m = 4.0 / 3.0 * std::numbers::pi * r1 * r1 * r1 * 7800;
  EXPECT_NEAR(critical_timestep_s(ContactLaw::hertz_mindlin, p, r1, m),
              std::numbers::pi * r1 * std::sqrt(7800 / g) / (0.1631 * 0.3 + 0.8766), 1e-12);
}

// Mindlin tangential loading at a fixed overlap: sphere 2 slides along y at constant speed (both
// kinematic). The tangential force grows as kt v t with kt = 8 G* a, a = sqrt(R* delta), up to
// mu fn with fn = 4/3 E* a delta, then stays there.
TEST(MindlinTangential, SpringThenCoulombAtFixedOverlap) {
  SceneSettings set = hertz_settings();
  const double overlap = 2e-7;
  Scene s = pair(-overlap, set, 20e-6, 30e-6);
  Particles& p = s.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    p.inv_mass[i] = 0.0;
    p.inv_inertia[i] = 0.0;
  }
  const std::size_t b = s.index_of(1);
  const double v = 1e-3;
  p.vy[b] = v;
  const double rs = 20e-6 * 30e-6 / 50e-6, a = std::sqrt(rs * overlap);
  const double es = 50e6 / (2 * (1 - 0.0625)), gs = 50e6 / (4 * 1.75 * 1.25);
  const double kt = 8 * gs * a, fn = 4.0 / 3.0 * es * a * overlap;
  const double mu = set.params.friction_coefficient, dt = s.timestep_s();
  const int slip_step = static_cast<int>(mu * fn / (kt * v * dt));
  ASSERT_GT(slip_step, 50);
  for (int k = 1; k <= slip_step / 2; ++k) s.step(true);
  const std::size_t ia = s.index_of(0);
  const double expected = kt * v * dt * (slip_step / 2);
  EXPECT_NEAR(p.fy[ia], expected, 0.01 * expected);
  for (int k = 0; k < 2 * slip_step; ++k) s.step(true);
  EXPECT_NEAR(std::hypot(p.fy[ia], p.fz[ia]), mu * fn, 0.02 * mu * fn);
}

// Rolling resistance: two equal spheres in a periodic row (each touches the other on both sides, at
// the same overlap), spinning in opposite senses so that they roll without slipping. Only rolling
// moments act: each contact's is capped at mu_r R* fn, so each sphere decelerates at
// 2 mu_r R* fn / I and stops at t = w0 I / (2 mu_r R* fn), then stays (nearly) at rest.
TEST(RollingSds, RollingPairStopsWhenTheClosedFormSays) {
  SceneSettings set = testing::undamped_paper_settings();
  set.rolling = RollingModel::sds;
  set.params.rolling_friction = 0.1;
  const double overlap = 1e-7, lx = 4 * kR - 2 * overlap;
  Particles p;
  p.add(kR, 5 * kR, 5 * kR, kR, kRho);
  p.add(3 * kR - overlap, 5 * kR, 5 * kR, kR, kRho);
  Scene s(std::move(p), PeriodicCell::box(lx, 10 * kR, 10 * kR), set);
  ASSERT_EQ(s.pair_list().pairs.size(), 2u);
  const double w0 = 1e5;
  s.particles().wz[s.index_of(0)] = w0;
  s.particles().wz[s.index_of(1)] = -w0;
  const double kn = 2 * 50e6 * kR * kR / (2 * kR), fn = kn * overlap, rs = 0.5 * kR;
  const double inertia = 0.4 * mass(kR) * kR * kR, m = 2 * 0.1 * rs * fn;
  const double t_stop = w0 * inertia / m;
  while (s.time_s() < 0.5 * t_stop) s.step(true);
  const double w_half = s.particles().wz[s.index_of(0)];
  const double expect_half = w0 - m / inertia * s.time_s();
  EXPECT_NEAR(w_half, expect_half, 0.01 * w0) << "t = " << s.time_s() << " s of " << t_stop << " s";
  EXPECT_NEAR(s.particles().wz[s.index_of(1)], -w_half, 1e-9 * w0);
  // No rolling moment is a force: the spheres stay where they were, up to rounding.
  EXPECT_LT(std::abs(s.particles().vx[s.index_of(0)]), 1e-9);
  while (s.time_s() < 2.0 * t_stop) s.step(true);
  EXPECT_LT(std::abs(s.particles().wz[s.index_of(0)]), 0.02 * w0);
  // Without rolling resistance they keep spinning.
  set.rolling = RollingModel::none;
  Particles q;
  q.add(kR, 5 * kR, 5 * kR, kR, kRho);
  q.add(3 * kR - overlap, 5 * kR, 5 * kR, kR, kRho);
  Scene free_spin(std::move(q), PeriodicCell::box(lx, 10 * kR, 10 * kR), set);
  free_spin.particles().wz[0] = w0;
  free_spin.particles().wz[1] = -w0;
  while (free_spin.time_s() < t_stop) free_spin.step(true);
  EXPECT_NEAR(std::abs(free_spin.particles().wz[0]), w0, 1e-6 * w0);
}

}  // namespace
}  // namespace pendular::dem
