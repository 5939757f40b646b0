// The capillary law wired into the DEM step (core/dem): two-sphere forces against the table and
// the direct Laplace-Young solve, meniscus life cycle per mode through real steps and neighbour
// rebuilds, the capillary stress kept apart from the contact stress, the out-of-domain error, and
// a dry scene left untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bridge/branch.h"
#include "dem/loose_cloud.h"
#include "dem/scene.h"
#include "../capillary/fixtures.h"
#include "capillary/capillary_pair.h"

namespace pendular::wet {
namespace {

using namespace pendular::capillary;

using dem::ForceType;
using dem::Scene;
using capillary::test::kGamma;
using capillary::test::kSuction;
using capillary::test::kTheta;
using capillary::test::scene_table;

constexpr double kR1 = 0.02e-3, kR2 = 0.035e-3;  // r = 1.75, u* = 9.59: inside the scene table
constexpr double kX0 = 0.2e-3, kYZ = 0.25e-3;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

double ustar() { return kSuction * kR2 / kGamma; }
double rupture_dstar() { return bridge::rupture(kR2 / kR1, kTheta, ustar()).dstar_rupture; }

dem::SceneSettings settings(std::optional<CapillaryParams> cap) {
  dem::SceneSettings s;
  s.law = dem::ContactLaw::linear;
  s.local_damping = 0.0;
  s.neighbor.skin_m = 2e-6;
  s.neighbor.sort_particles = false;
  s.capillary = cap;
  return s;
}

// Two spheres on the x axis, sphere 2 at surface gap gap_m from sphere 1 (< 0: overlap).
Scene pair_scene(double gap_m, std::optional<CapillaryParams> cap, double r1 = kR1, double r2 = kR2) {
  dem::Particles p;
  p.add(kX0, kYZ, kYZ, r1, 2650.0);
  p.add(kX0 + r1 + r2 + gap_m, kYZ, kYZ, r2, 2650.0);
  return Scene(std::move(p), dem::PeriodicCell::box(0.5e-3, 0.5e-3, 0.5e-3), settings(cap));
}

// Puts sphere 2 back at the given gap, both at rest (the steps moved them a little).
void place(Scene& s, double gap_m) {
  dem::Particles& p = s.particles();
  p.x[0] = kX0;
  p.x[1] = kX0 + kR1 + kR2 + gap_m;
  for (std::size_t i = 0; i < 2; ++i) {
    p.y[i] = p.z[i] = kYZ;
    p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
  }
}

bool meniscus_present(const Scene& s) {
  EXPECT_EQ(s.pair_list().meniscus.size(), s.pair_list().pairs.size());
  for (const Meniscus& m : s.pair_list().meniscus)
    if (m.present) return true;
  return false;
}

double table_force_n(double gap_m) {
  const tables::BridgeValues v = scene_table().lookup(kR2 / kR1, ustar(), std::max(gap_m, 0.0) / kR2);
  EXPECT_EQ(v.status, tables::LookupStatus::bridge);
  return 2 * std::numbers::pi * kGamma * kR2 * v.fstar;
}

// contacts_then_stretched: formed at contact, it survives a forced rebuild while stretched, pulls
// with 2 pi gamma R2 F* (table; direct solve within the table's bound), ruptures beyond d*_rupt
// and does not re-form without a new contact.
TEST(DemCapillary, StretchedMeniscusForceSurvivesRebuildAndRuptures) {
  Scene s = pair_scene(-1e-9, capillary::test::params(MeniscusMode::contacts_then_stretched));
  EXPECT_GE(s.settings().neighbor.range_factor, rupture_dstar());
  s.step(true);
  ASSERT_EQ(s.last_measure().contacts, 1);
  EXPECT_EQ(s.last_measure().menisci, 1);
  ASSERT_TRUE(meniscus_present(s));

  const double drupt = rupture_dstar();
  const double gap = 0.3 * drupt * kR2;
  place(s, gap);
  s.rebuild_neighbors();  // forced rebuild while stretched (no spring left: only the meniscus)
  ASSERT_EQ(s.pair_list().pairs.size(), 1u);
  ASSERT_TRUE(meniscus_present(s)) << "the rebuild dropped a stretched meniscus";
  s.step(true);
  const dem::Particles& p = s.particles();
  const double f = p.fx[0];
  EXPECT_GT(f, 0.0);  // attractive: sphere 1 pulled towards sphere 2 (+x)
  EXPECT_EQ(p.fx[1], -f);
  EXPECT_EQ(p.fy[0], 0.0);
  EXPECT_EQ(p.fz[0], 0.0);
  EXPECT_LE(rel(f, table_force_n(gap)), 1e-12);
  const auto ref = bridge::at_distance(kR2 / kR1, kTheta, ustar(), 0.3 * drupt);
  ASSERT_EQ(ref.status, bridge::Status::ok);
  const double bound = scene_table().lookup(kR2 / kR1, ustar(), 0.3 * drupt).error_bound;
  EXPECT_LE(rel(f, 2 * std::numbers::pi * kGamma * kR2 * ref.bridge.fstar), bound);
  EXPECT_EQ(s.last_measure().contacts, 0);
  EXPECT_EQ(s.last_measure().menisci, 1);

  // Stress of this configuration: capillary only, tensile, -F L along x (Love-Weber, compression
  // positive); nothing in the contact slot.
  const double len = kR1 + kR2 + gap;
  const Eigen::Matrix3d mc = s.last_measure().stress.moment_nm[static_cast<std::size_t>(ForceType::kCapillary)];
  const Eigen::Matrix3d mk = s.last_measure().stress.moment_nm[static_cast<std::size_t>(ForceType::kContact)];
  EXPECT_LE(rel(mc(0, 0), -f * len), 1e-12);
  EXPECT_LT(mc(0, 0), 0.0);
  EXPECT_EQ(mc(1, 1), 0.0);
  EXPECT_EQ(mc(0, 1), 0.0);
  EXPECT_EQ(mk.norm(), 0.0);

  // Beyond rupture (still inside the list): no force, meniscus gone.
  place(s, 1.02 * drupt * kR2);
  s.rebuild_neighbors();
  ASSERT_EQ(s.pair_list().pairs.size(), 1u);
  s.step(true);
  EXPECT_EQ(s.particles().fx[0], 0.0);
  EXPECT_EQ(s.last_measure().menisci, 0);
  EXPECT_FALSE(meniscus_present(s));
  EXPECT_EQ(s.last_measure().stress.moment_nm[static_cast<std::size_t>(ForceType::kCapillary)].norm(), 0.0);

  // Back within rupture without a contact: history mode, no new meniscus.
  place(s, gap);
  s.step(true);
  EXPECT_EQ(s.particles().fx[0], 0.0);
  EXPECT_FALSE(meniscus_present(s));
}

TEST(DemCapillary, ContactsOnlyDropsTheMeniscusOnSeparation) {
  Scene s = pair_scene(-1e-9, capillary::test::params(MeniscusMode::contacts_only));
  EXPECT_EQ(s.settings().neighbor.range_factor, 0.0);
  s.step(true);
  EXPECT_EQ(s.last_measure().menisci, 1);
  ASSERT_TRUE(meniscus_present(s));
  place(s, 0.3 * rupture_dstar() * kR2);
  s.step(true);
  EXPECT_EQ(s.particles().fx[0], 0.0);
  EXPECT_EQ(s.last_measure().menisci, 0);
  EXPECT_FALSE(meniscus_present(s));
}

TEST(DemCapillary, AllAdmissibleFormsWithoutContact) {
  const double gap = 0.5 * rupture_dstar() * kR2;
  Scene s = pair_scene(gap, capillary::test::params(MeniscusMode::all_admissible));
  ASSERT_EQ(s.pair_list().pairs.size(), 1u);
  s.step(true);
  EXPECT_EQ(s.last_measure().contacts, 0);
  EXPECT_EQ(s.last_measure().menisci, 1);
  EXPECT_GT(s.particles().fx[0], 0.0);
  EXPECT_LE(rel(s.particles().fx[0], table_force_n(gap)), 1e-12);
  place(s, 1.02 * rupture_dstar() * kR2);
  s.step(true);
  EXPECT_EQ(s.particles().fx[0], 0.0);
  EXPECT_FALSE(meniscus_present(s));
}

// In contact: the contact part of the stress is bitwise the dry scene's; the capillary part is the
// table's contact-value force, tensile, in its own slot; the net force is their sum.
TEST(DemCapillary, CapillaryStressIsKeptApartFromContactStress) {
  const double overlap = 2e-8;
  Scene wet = pair_scene(-overlap, capillary::test::params(MeniscusMode::contacts_then_stretched));
  Scene dry = pair_scene(-overlap, std::nullopt);
  wet.step(true);
  dry.step(true);
  const auto& mw = wet.last_measure().stress.moment_nm;
  const auto& md = dry.last_measure().stress.moment_nm;
  const std::size_t kc = static_cast<std::size_t>(ForceType::kContact);
  const std::size_t kcap = static_cast<std::size_t>(ForceType::kCapillary);
  EXPECT_EQ(mw[kc], md[kc]);
  EXPECT_GT(md[kc](0, 0), 0.0);
  EXPECT_EQ(md[kcap].norm(), 0.0);
  const double fcap = table_force_n(0.0);
  const double len = kR1 + kR2 - overlap;
  EXPECT_LE(rel(mw[kcap](0, 0), -fcap * len), 1e-12);
  EXPECT_LE(rel(wet.particles().fx[0], dry.particles().fx[0] + fcap), 1e-12);
  EXPECT_LT(wet.last_measure().stress.total_stress_pa(1.0)(0, 0), md[kc](0, 0));
}

TEST(DemCapillary, PairOutsideTheTableIsAnErrorNamingThePair) {
  // At setup: check_radii on the scene's radii.
  try {
    pair_scene(-1e-9, capillary::test::params(), 0.01e-3, kR2);  // r = 3.5 > the table's 3
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the bridge table"), std::string::npos) << e.what();
  }
  // In a step: a radius changed behind the scene's back, with a stretched meniscus to look up.
  Scene s = pair_scene(-1e-9, capillary::test::params());
  s.step(false);
  ASSERT_TRUE(meniscus_present(s));
  s.particles().radius[0] = 0.01e-3;
  const double x1 = s.particles().x[1];
  const std::int64_t steps = s.steps_done();
  try {
    s.step(true);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("particles 0, 1"), std::string::npos) << w;
    EXPECT_NE(w.find("outside the bridge table"), std::string::npos) << w;
  }
  EXPECT_EQ(s.steps_done(), steps);  // not integrated
  EXPECT_EQ(s.particles().x[1], x1);
}

TEST(DemCapillary, InvalidParamsAreRefusedAtSetup) {
  CapillaryParams p = capillary::test::params();
  p.theta_deg = 30;
  EXPECT_THROW(pair_scene(0.0, p), std::invalid_argument);
  p = capillary::test::params();
  p.table = nullptr;
  EXPECT_THROW(pair_scene(0.0, p), std::invalid_argument);
  p.mode = MeniscusMode::dry;  // dry needs no table: a dry scene
  EXPECT_EQ(pair_scene(0.0, p).capillary(), nullptr);
}

// A compressed cloud of the paper's PSD (inside the scene table): wet forces balance (owned and
// foreign contributions) with 2 threads, and 1 and 2 threads agree; a dry-mode block leaves the
// dry scene bitwise unchanged.
Scene cloud(int threads, std::optional<CapillaryParams> cap) {
  dem::CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.35;
  spec.seed = 5;
  dem::Packing pk = dem::make_loose_cloud(spec, dem::ParticleSizeDistribution::paper_default());
  dem::SceneSettings set;
  set.threads = threads;
  set.capillary = cap;
  Scene s(std::move(pk.particles), pk.cell, set);
  s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
  return s;
}

TEST(DemCapillary, WetCloudBalancesForcesAndAgreesAcrossThreads) {
  Scene a = cloud(1, capillary::test::params()), b = cloud(2, capillary::test::params());
  for (int k = 0; k < 1500; ++k) {
    a.step(false);
    b.step(false);
  }
  a.step(true);
  b.step(true);
  ASSERT_GT(b.last_measure().menisci, 0);
  EXPECT_EQ(a.last_measure().menisci, b.last_measure().menisci);
  const dem::Particles& p = b.particles();
  double sx = 0, sy = 0, sz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sx += p.fx[i];
    sy += p.fy[i];
    sz += p.fz[i];
  }
  const double scale = b.last_measure().contact_force_sum_n + 1e-9;
  EXPECT_LT(std::abs(sx) + std::abs(sy) + std::abs(sz), 1e-12 * scale * static_cast<double>(p.size()));
  const Eigen::Matrix3d ca = a.last_measure().stress.moment_nm[1], cb = b.last_measure().stress.moment_nm[1];
  EXPECT_LT(ca.trace(), 0.0);  // capillary stress is tensile
  EXPECT_LE((ca - cb).norm(), 1e-6 * ca.norm());
}

TEST(DemCapillary, DryModeBlockLeavesDryScenesBitwiseUnchanged) {
  CapillaryParams dry_block = capillary::test::params(MeniscusMode::dry);
  Scene a = cloud(2, std::nullopt), b = cloud(2, dry_block);
  for (int k = 0; k < 1000; ++k) {
    a.step(k % 100 == 0);
    b.step(k % 100 == 0);
  }
  EXPECT_EQ(b.capillary(), nullptr);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.last_measure().stress.moment_nm[0], b.last_measure().stress.moment_nm[0]);
  EXPECT_EQ(a.last_measure().menisci, 0);
}

}  // namespace
}  // namespace pendular::wet
