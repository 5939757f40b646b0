// The wet kernel's per-pair lookup caches (PairList::bridge) skip only lookups whose result is
// known bit for bit: a scene that forgets them before every step follows the same trajectory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "dem/loose_cloud.h"
#include "dem/psd.h"
#include "dem/scene.h"
#include "dem/simd.h"
#include "tables/bridge_table.h"
#include "capillary/capillary_params.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

// The paper's scene (theta = 20 deg, u_c = 20 kPa, gamma = 0.073 N/m) over its PSD's radii.
const tables::BridgeTable& table() {
  static const tables::BridgeTable t = [] {
    tables::TableSpec s;
    s.theta_deg = 20;
    s.rmin_m = 0.0145e-3;
    s.rmax_m = 0.0435e-3;
    s.suctions_pa = {20e3};
    s.gamma_n_per_m = 0.073;
    s.rel_accuracy = 1e-4;
    auto b = tables::BridgeTable::build(s, 2);
    if (!b) throw std::runtime_error("test table: build failed");
    return *b;
  }();
  return t;
}

Scene cloud(capillary::MeniscusMode mode, int threads, double skin_m = 0.0, Simd simd = Simd::automatic) {
  CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.35;
  spec.seed = 5;
  Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  SceneSettings set;
  set.threads = threads;
  set.neighbor.skin_m = skin_m;
  set.simd = simd;
  set.capillary = capillary::CapillaryParams{20e3, 0.073, 20, mode, std::shared_ptr<const tables::BridgeTable>(std::shared_ptr<const tables::BridgeTable>{}, &table())};
  Scene s(std::move(pk.particles), pk.cell, set);
  s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
  return s;
}

void expect_same_trajectory(capillary::MeniscusMode mode, int threads) {
  Scene a = cloud(mode, threads), b = cloud(mode, threads);
  std::int64_t menisci = 0;
  for (int k = 0; k < 1500; ++k) {
    const bool measure = k % 100 == 99;
    b.forget_lookup_caches();
    a.step(measure);
    b.step(measure);
    if (measure) {
      ASSERT_EQ(a.last_measure().menisci, b.last_measure().menisci) << "step " << k;
      menisci += a.last_measure().menisci;
    }
  }
  EXPECT_GT(menisci, 0);
  EXPECT_GT(a.pair_list().rebuild_count, 1);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vy, b.particles().vy);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
  ASSERT_EQ(a.pair_list().meniscus.size(), b.pair_list().meniscus.size());
  for (std::size_t q = 0; q < a.pair_list().meniscus.size(); ++q) {
    const capillary::Meniscus &ma = a.pair_list().meniscus[q], &mb = b.pair_list().meniscus[q];
    ASSERT_EQ(ma.present, mb.present) << q;
    ASSERT_EQ(ma.fstar, mb.fstar) << q;
  }
}

// The blocked kernel (a: vectorised contact law, then a capillary pass) against the scalar rows (b,
// measuring every step): same trajectory bit for bit, and a's measuring steps (one in seven) give
// b's sums, capillary stress and meniscus count included, bit for bit.
void expect_blocked_matches_scalar(capillary::MeniscusMode mode, int threads, Simd simd, int steps = 1500,
                                   ContactLaw law = ContactLaw::linear, RollingModel rolling = RollingModel::none) {
  Scene a = cloud(mode, threads, 0.0, simd), b = cloud(mode, threads);
  ASSERT_EQ(a.simd(), simd);
  for (Scene* s : {&a, &b}) {
    s->settings().law = law;
    s->settings().rolling = rolling;
    s->settings().params.rolling_friction = 0.1;
  }
  b.settings().pair_kernel = PairKernel::scalar;
  const int compared =
      testing::step_comparing_measures(a, b, steps, 7, [](const StepMeasure& m) { return m.menisci > 0; });
  if (::testing::Test::HasFailure()) return;
  a.step(true);
  b.step(true);
  EXPECT_GT(compared, steps / 14);
  EXPECT_GT(a.last_measure().menisci, 0);
  EXPECT_EQ(a.last_measure().menisci, b.last_measure().menisci);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.particles().wx, b.particles().wx);
}

// Each lane width in-process; skipped, with the reason, where the CPU lacks it.
class WetLanes : public ::testing::TestWithParam<Simd> {
 protected:
  void SetUp() override {
    if (!cpu_supports(GetParam())) GTEST_SKIP() << "this CPU has no " << to_string(GetParam()) << " lanes";
  }
};

TEST_P(WetLanes, BlockedKernelMatchesScalarDefaultMode) {
  expect_blocked_matches_scalar(capillary::MeniscusMode::contacts_then_stretched, 1, GetParam());
}
TEST_P(WetLanes, BlockedKernelMatchesScalarTwoThreads) {
  expect_blocked_matches_scalar(capillary::MeniscusMode::contacts_then_stretched, 2, GetParam(), 800);
}
TEST_P(WetLanes, BlockedKernelMatchesScalarHertzMindlinWithRolling) {
  expect_blocked_matches_scalar(capillary::MeniscusMode::contacts_then_stretched, 1, GetParam(), 1500,
                                ContactLaw::hertz_mindlin, RollingModel::sds);
}
TEST_P(WetLanes, BlockedKernelMatchesScalarOtherModes) {
  expect_blocked_matches_scalar(capillary::MeniscusMode::contacts_only, 1, GetParam());
  expect_blocked_matches_scalar(capillary::MeniscusMode::all_admissible, 1, GetParam());
}

// Measure::normal_stresses sums only the moments' diagonal: it is the full measurement's diagonal
// bit for bit, every scalar too, its off-diagonal moments are NaN (not measured), and the trajectory
// does not depend on which of the two a step took. Dry and wet kernels, blocked and scalar rows.
void expect_normal_stresses_are_the_full_diagonal(capillary::MeniscusMode mode, Simd simd, PairKernel kernel,
                                                  int threads = 1) {
  Scene a = cloud(mode, threads, 0.0, simd), b = cloud(mode, threads, 0.0, simd);
  a.settings().particles_per_chunk = b.settings().particles_per_chunk = 64;  // several chunks, several chains
  a.settings().pair_kernel = b.settings().pair_kernel = kernel;
  int contacts = 0;
  for (int k = 0; k < 4000; ++k) {
    a.step(Measure::normal_stresses);
    b.step(Measure::full);
    const StepMeasure &ma = a.last_measure(), &mb = b.last_measure();
    ASSERT_EQ(ma.contacts, mb.contacts) << "step " << k;
    ASSERT_EQ(ma.menisci, mb.menisci) << "step " << k;
    ASSERT_EQ(ma.affine_stiffness_n_m, mb.affine_stiffness_n_m) << "step " << k;
    ASSERT_EQ(ma.contact_force_sum_n, mb.contact_force_sum_n) << "step " << k;
    ASSERT_EQ(ma.elastic_energy_j, mb.elastic_energy_j) << "step " << k;
    ASSERT_EQ(ma.net_force_sum_n, mb.net_force_sum_n) << "step " << k;
    // A dry scene has no capillary moment at all (zero, not a measurement).
    const std::size_t types = mode == capillary::MeniscusMode::dry ? 1 : kForceTypeCount;
    for (std::size_t t = 0; t < types; ++t)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const double x = ma.stress.moment_nm[t](r, c), y = mb.stress.moment_nm[t](r, c);
          if (r == c)
            ASSERT_EQ(x, y) << "step " << k << " type " << t << " (" << r << ", " << c << ")";
          else
            ASSERT_TRUE(std::isnan(x) && std::isfinite(y)) << "step " << k << " type " << t << " (" << r << ", " << c << ")";
        }
    contacts = std::max<int>(contacts, static_cast<int>(ma.contacts));
  }
  EXPECT_GT(contacts, 10);  // the compaction has made contacts: the moments were not all zero
  if (mode != capillary::MeniscusMode::dry) {
    EXPECT_GT(a.last_measure().menisci, 0);
  }
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vy, b.particles().vy);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
}

TEST_P(WetLanes, NormalStressMeasureIsTheFullMeasuresDiagonal) {
  for (auto mode : {capillary::MeniscusMode::dry, capillary::MeniscusMode::contacts_then_stretched})
    for (auto kernel : {PairKernel::blocked, PairKernel::scalar}) {
      SCOPED_TRACE(std::string(capillary::to_string(mode)) + (kernel == PairKernel::scalar ? ", scalar rows" : ", blocked"));
      expect_normal_stresses_are_the_full_diagonal(mode, GetParam(), kernel);
    }
  SCOPED_TRACE("contacts_then_stretched, blocked, 2 threads");
  expect_normal_stresses_are_the_full_diagonal(capillary::MeniscusMode::contacts_then_stretched, GetParam(),
                                               PairKernel::blocked, 2);
}

// Wet steps sum in chunk order too: 1, 2 and 3 threads give the same bits, menisci and capillary
// stresses included (4 chunks of a 300-particle cloud).
void expect_same_wet_bits_on_any_thread_count(capillary::MeniscusMode mode) {
  const auto make = [&](int threads) {
    Scene s = cloud(mode, threads);
    s.settings().particles_per_chunk = 64;
    return s;
  };
  Scene one = make(1), two = make(2), three = make(3);
  for (int k = 0; k < 1200; ++k) {
    const bool measure = k % 100 == 99;
    one.step(measure);
    two.step(measure);
    three.step(measure);
    if (!measure) continue;
    for (const Scene* s : {&two, &three}) {
      ASSERT_EQ(one.last_measure().menisci, s->last_measure().menisci) << "step " << k;
      ASSERT_EQ(one.last_measure().stress.moment_nm[1], s->last_measure().stress.moment_nm[1])
          << "step " << k;
      ASSERT_EQ(one.last_measure().stress.moment_nm[0], s->last_measure().stress.moment_nm[0])
          << "step " << k;
    }
  }
  EXPECT_GT(one.last_measure().menisci, 0);
  for (const Scene* s : {&two, &three}) {
    EXPECT_EQ(one.particles().x, s->particles().x) << s->settings().threads << " threads";
    EXPECT_EQ(one.particles().wy, s->particles().wy) << s->settings().threads << " threads";
  }
}

TEST(WetKernel, SameBitsOnAnyThreadCountDefaultMode) {
  expect_same_wet_bits_on_any_thread_count(capillary::MeniscusMode::contacts_then_stretched);
}
TEST(WetKernel, SameBitsOnAnyThreadCountAllAdmissible) {
  expect_same_wet_bits_on_any_thread_count(capillary::MeniscusMode::all_admissible);
}

INSTANTIATE_TEST_SUITE_P(Lanes, WetLanes, ::testing::Values(Simd::sse2, Simd::avx2, Simd::avx512),
                         [](const ::testing::TestParamInfo<Simd>& i) { return std::string(to_string(i.param)); });

// The default mode lists a pair beyond contact + skin only while it holds a meniscus
// (NeighborSettings::range_for_menisci_only): the same trajectory, bit for bit, as a list of
// every pair within the capillary range, through compaction and then an expansion that stretches
// and breaks menisci across rebuilds. The skin is 0.1 um, below the gaps the stretched menisci reach
// (with the default skin, 0.4 Rmin, they never leave it here and the test could not fail).
TEST(WetKernel, ListingOnlyMenisciBeyondContactLeavesTheTrajectoryUnchanged) {
  Scene a = cloud(capillary::MeniscusMode::contacts_then_stretched, 1, 1e-7);
  Scene b = cloud(capillary::MeniscusMode::contacts_then_stretched, 1, 1e-7);
  ASSERT_TRUE(a.settings().neighbor.range_for_menisci_only);
  b.settings().neighbor.range_for_menisci_only = false;
  b.rebuild_neighbors();
  std::int64_t most_stretched = 0;
  std::size_t fewer_pairs = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k == 1500) {  // expand: contacts open, their menisci stretch and break
      a.cell().set_velocity_gradient(1500.0 * Eigen::Matrix3d::Identity());
      b.cell().set_velocity_gradient(1500.0 * Eigen::Matrix3d::Identity());
    }
    const bool measure = k % 50 == 49;
    a.step(measure);
    b.step(measure);
    if (measure) {
      ASSERT_EQ(a.last_measure().menisci, b.last_measure().menisci) << "step " << k;
      ASSERT_EQ(a.last_measure().contacts, b.last_measure().contacts) << "step " << k;
      most_stretched = std::max(most_stretched, a.last_measure().menisci - a.last_measure().contacts);
      if (a.pair_list().pairs.size() < b.pair_list().pairs.size()) ++fewer_pairs;
    }
  }
  std::cout << "stretched " << most_stretched << " fewer " << fewer_pairs << " rebuilds " << a.pair_list().rebuild_count << "\n";
  EXPECT_GT(most_stretched, 5);    // menisci apart existed
  EXPECT_GT(fewer_pairs, 10u);     // and the shorter list was shorter
  EXPECT_GT(a.pair_list().rebuild_count, 5) << most_stretched << " " << fewer_pairs;
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vy, b.particles().vy);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
}

TEST(WetKernel, LookupCachesLeaveTheDefaultModeBitwiseUnchanged) {
  expect_same_trajectory(capillary::MeniscusMode::contacts_then_stretched, 1);
}
TEST(WetKernel, LookupCachesLeaveContactsOnlyBitwiseUnchanged) {
  expect_same_trajectory(capillary::MeniscusMode::contacts_only, 1);
}
TEST(WetKernel, LookupCachesLeaveAllAdmissibleBitwiseUnchanged) {
  expect_same_trajectory(capillary::MeniscusMode::all_admissible, 1);
}

}  // namespace
}  // namespace pendular::dem
