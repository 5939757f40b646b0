// Interactions across periodic images, in rectangular and sheared cells, and a brute-force check
// of the neighbour list while the cell deforms.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "dem/loose_cloud.h"
#include "dem/measurements.h"
#include "dem/scene.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

constexpr double kR = 25e-6;

// Two spheres overlapping by `overlap` along x across the x = 0 face.
TEST(Periodic, ContactAcrossFaceMatchesInteriorContact) {
  const double len = 0.4e-3, overlap = 1e-7;
  Particles across;
  across.add(0.5 * (2 * kR - overlap) - 1e-9, 0.2e-3, 0.2e-3, kR, 2650.0);
  across.add(len - 0.5 * (2 * kR - overlap) - 1e-9, 0.2e-3, 0.2e-3, kR, 2650.0);
  Scene s(std::move(across), PeriodicCell::box(len, len, len), testing::undamped_paper_settings());
  s.step(true);
  ASSERT_EQ(s.last_measure().contacts, 1);
  const double kn = 50e6 * kR;  // 2Y R R / 2R
  const std::size_t a = s.index_of(0), b = s.index_of(1);
  // Sphere 0 sits just right of x = 0, its partner's image is to its left: it is pushed to +x.
  EXPECT_NEAR(s.particles().fx[a], kn * overlap, 1e-6 * kn * overlap);
  EXPECT_NEAR(s.particles().fx[b], -kn * overlap, 1e-6 * kn * overlap);
}

// A contact through the corner image (shift in x, y and z at once) in a sheared cell.
TEST(Periodic, ContactThroughCornerOfShearedCell) {
  Eigen::Matrix3d h;
  h << 0.4e-3, 0.1e-3, 0.05e-3,  //
      0.0, 0.4e-3, 0.08e-3,      //
      0.0, 0.0, 0.4e-3;
  PeriodicCell cell(h);
  const Eigen::Vector3d p0 = h * Eigen::Vector3d(0.02, 0.03, 0.01);
  const Eigen::Vector3d dir = Eigen::Vector3d(-1, -1, -1).normalized();
  const double overlap = 1e-7;
  // Partner's image at p0 + (2R - overlap) dir; the partner itself sits one cell vector further.
  const Eigen::Vector3d img = p0 + (2 * kR - overlap) * dir;
  const Eigen::Vector3d p1 = img + h * Eigen::Vector3d(1, 1, 1);
  Particles p;
  p.add(p0[0], p0[1], p0[2], kR, 2650.0);
  p.add(p1[0], p1[1], p1[2], kR, 2650.0);
  Scene s(std::move(p), cell, testing::undamped_paper_settings());
  s.step(true);
  ASSERT_EQ(s.last_measure().contacts, 1);
  const std::size_t a = s.index_of(0);
  const Eigen::Vector3d f(s.particles().fx[a], s.particles().fy[a], s.particles().fz[a]);
  const double kn = 50e6 * kR;
  EXPECT_NEAR((f - (-kn * overlap) * dir).norm(), 0.0, 1e-6 * kn * overlap);
}

// Contacts found through the pair list equal the brute-force set over all 27 images, at the start
// and after the cell has been sheared and compressed past several rebuilds.
std::set<std::tuple<std::uint32_t, std::uint32_t>> brute_force_contacts(const Scene& s) {
  std::set<std::tuple<std::uint32_t, std::uint32_t>> out;
  const Particles& p = s.particles();
  const Eigen::Matrix3d& h = s.cell().h();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            // Positions may be unwrapped between rebuilds: reduce the difference first.
            Eigen::Vector3d d(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
            Eigen::Vector3d sd = s.cell().h_inverse() * d;
            for (int k = 0; k < 3; ++k) sd[k] -= std::round(sd[k]);
            d = h * (sd + Eigen::Vector3d(a, b, c));
            const double rs = p.radius[i] + p.radius[j];
            if (d.squaredNorm() < rs * rs) {
              out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
            }
          }
    }
  }
  return out;
}

std::set<std::tuple<std::uint32_t, std::uint32_t>> list_contacts(const Scene& s) {
  std::set<std::tuple<std::uint32_t, std::uint32_t>> out;
  const Particles& p = s.particles();
  const Eigen::Matrix3d& h = s.cell().h();
  for (const Pair& pr : s.pair_list().pairs) {
    const auto sh = image_shift(pr.image);
    const Eigen::Vector3d d = Eigen::Vector3d(p.x[pr.j] - p.x[pr.i], p.y[pr.j] - p.y[pr.i], p.z[pr.j] - p.z[pr.i]) +
                              h * Eigen::Vector3d(sh[0], sh[1], sh[2]);
    const double rs = p.radius[pr.i] + p.radius[pr.j];
    if (d.squaredNorm() < rs * rs) out.insert({std::min(p.id[pr.i], p.id[pr.j]), std::max(p.id[pr.i], p.id[pr.j])});
  }
  return out;
}

TEST(Periodic, PairListMatchesBruteForceWhileCellDeforms) {
  CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.3;
  spec.seed = 7;
  Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  SceneSettings set;  // damped, sorted: the production configuration
  set.threads = 2;
  Scene s(std::move(pk.particles), pk.cell, set);
  // Random velocities so particles cross faces; shear plus compression of the cell.
  std::mt19937_64 rng(3);
  Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = 0.2 * (uniform01(rng) - 0.5);
    p.vy[i] = 0.2 * (uniform01(rng) - 0.5);
    p.vz[i] = 0.2 * (uniform01(rng) - 0.5);
  }
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  l(0, 1) = 400.0;  // simple shear rate, 1/s
  l(0, 0) = l(1, 1) = l(2, 2) = -1000.0;
  s.cell().set_velocity_gradient(l);
  const std::int64_t rebuilds0 = s.pair_list().rebuild_count;
  std::size_t max_contacts = 0;
  for (int round = 0; round < 6; ++round) {
    for (int k = 0; k < 500; ++k) s.step(false);
    const auto bf = brute_force_contacts(s);
    EXPECT_EQ(list_contacts(s), bf) << "round " << round;
    max_contacts = std::max(max_contacts, bf.size());
  }
  EXPECT_GT(s.pair_list().rebuild_count, rebuilds0 + 2);
  EXPECT_GT(max_contacts, 10u) << "the test should exercise actual contacts";
  EXPECT_GT(std::abs(s.cell().h()(0, 1)), 0.04 * s.cell().h()(0, 0)) << "cell should be sheared";
}

TEST(Periodic, ThinCellIsRejected) {
  Particles p;
  p.add(1e-5, 1e-5, 1e-5, kR, 2650.0);
  EXPECT_THROW(Scene(std::move(p), PeriodicCell::box(0.04e-3, 1e-3, 1e-3), testing::undamped_paper_settings()),
               std::runtime_error);
}

}  // namespace
}  // namespace pendular::dem

namespace pendular::dem {
namespace {

// A tangential spring across the periodic face must survive rebuilds that wrap a sphere to the
// other side (its image shift changes) and re-sort particles (their indices change).
TEST(Periodic, SpringSurvivesWrapAndSortAtRebuild) {
  const double len = 0.4e-3, overlap = 2e-7;
  Particles p;
  // Both touch across the x face, just above y = 0; sphere 1 slides down across y = 0, is wrapped
  // to y ~ len at the next rebuild and sorts into another bin.
  p.add(len - 0.5 * (2 * kR - overlap), 2e-8, 0.2e-3, kR, 2650.0);
  p.add(0.5 * (2 * kR - overlap), 2e-8, 0.2e-3, kR, 2650.0);
  SceneSettings set = testing::undamped_paper_settings();
  set.neighbor.sort_particles = true;
  Scene s(std::move(p), PeriodicCell::box(len, len, len), set);
  Particles& q = s.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    q.inv_mass[i] = 0.0;
    q.inv_inertia[i] = 0.0;
  }
  const double v = -1e-2;  // sphere with id 1 slides along -y, crossing y = 0
  q.vy[s.index_of(1)] = v;
  const double dt = s.timestep_s();
  const double ks = 0.5 * 50e6 * kR;
  int steps = 0;
  double last_expected = 0.0;
  for (int block = 0; block < 4; ++block) {
    for (int k = 0; k < 20; ++k) {
      s.step(true);
      ++steps;
    }
    s.rebuild_neighbors();  // wraps sphere 1 to y ~ len once it crossed, and re-sorts
    last_expected = ks * std::abs(v) * dt * steps;
  }
  s.step(true);
  ++steps;
  last_expected = ks * std::abs(v) * dt * steps;
  const std::size_t a = s.index_of(0);
  ASSERT_EQ(s.last_measure().contacts, 1);
  // Sphere 0 is dragged along -y by its partner: fy = -ks |v| t (the spring never reset).
  EXPECT_NEAR(q.fy[a], -last_expected, 0.02 * last_expected);
  EXPECT_GT(q.y[s.index_of(1)], 0.5 * len) << "sphere 1 should have been wrapped to the far side";
}

}  // namespace
}  // namespace pendular::dem
