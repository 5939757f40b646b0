// Whole-scene properties: determinism for a thread count, momentum balance, spatial sorting.
#include <cmath>

#include <gtest/gtest.h>

#include "dem/law/law_eval.h"
#include "dem/loose_cloud.h"
#include "dem/measurements.h"
#include "dem/scene.h"
#include "dem/simd.h"
#include "test_util.h"

namespace pendular::dem {
namespace {

Scene compressed_cloud(int threads, std::uint64_t seed = 5, Simd simd = Simd::automatic) {
  CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.35;
  spec.seed = seed;
  Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  SceneSettings set;
  set.threads = threads;
  set.simd = simd;
  Scene s(std::move(pk.particles), pk.cell, set);
  s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
  return s;
}

// Each lane width's blocked kernel is checked in-process against the scalar kernel (which has no
// lanes): on a CPU without the set the test says so and skips, never comparing a path with itself.
class SceneLanes : public ::testing::TestWithParam<Simd> {
 protected:
  void SetUp() override {
    if (!cpu_supports(GetParam())) GTEST_SKIP() << "this CPU has no " << to_string(GetParam()) << " lanes";
  }
};

TEST(Scene, BitwiseDeterministicForAGivenThreadCount) {
  Scene a = compressed_cloud(2), b = compressed_cloud(2);
  for (int k = 0; k < 3000; ++k) {
    a.step(k % 100 == 0);
    b.step(k % 100 == 0);
  }
  ASSERT_GT(a.last_measure().contacts, 0);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.particles().id, b.particles().id);
}

// The blocked, vectorised kernel (a) against the scalar rows (b, measuring every step): the same law
// arithmetic, so the trajectories agree bit for bit, with a sheared, compressed cell, rebuilds,
// every law and 1 or 2 threads; a's measuring steps (one in seven; the others unmeasured, which
// fuse the integration) give b's sums bit for bit.
void expect_blocked_kernel_matches_scalar(ContactLaw law, int threads, Simd simd, int steps = 2500,
                                          RollingModel rolling = RollingModel::none) {
  const auto make = [&] {
    Scene s = compressed_cloud(threads, 5, simd);
    s.settings().law = law;
    s.settings().rolling = rolling;
    s.settings().params.rolling_friction = 0.1;
    s.settings().pair_kernel = PairKernel::blocked;  // the cloud's list is below the automatic threshold
    if (law == ContactLaw::peer_linear) {
      s.settings().params.kn_n_per_m = 1450.0;
      s.settings().params.gamma_n_per_s = 2e6;
      s.settings().params.gamma_t_per_s = 1e6;
    }
    Eigen::Matrix3d l = -500.0 * Eigen::Matrix3d::Identity();
    l(0, 1) = 300.0;
    l(2, 0) = -200.0;
    s.cell().set_velocity_gradient(l);
    return s;
  };
  Scene a = make(), b = make();
  b.settings().pair_kernel = PairKernel::scalar;
  ASSERT_EQ(a.simd(), simd);
  const int compared =
      testing::step_comparing_measures(a, b, steps, 7, [](const StepMeasure& m) { return m.contacts > 0; });
  if (::testing::Test::HasFailure()) return;
  ASSERT_GT(b.last_measure().contacts, 0);
  EXPECT_GT(compared, 100);
  EXPECT_GT(a.pair_list().rebuild_count, 2);
  // The laws with a dashpot computed per step load the pairs' reduced masses; a rolling dashpot on a
  // stiffness set by the radii is a per-pair constant instead, and rolling and Hertz read R*
  // (filled from the first rebuild on).
  const bool rolls = rolling != RollingModel::none, hertz = law == ContactLaw::hertz_mindlin;
  const bool mass = law == ContactLaw::peer_linear || (rolls && hertz);
  const std::size_t np = a.pair_list().pairs.size();
  EXPECT_EQ(a.pair_list().reduced_mass.size(), mass ? np : 0u);
  EXPECT_EQ(a.pair_list().reduced_radius.size(), rolls || hertz ? np : 0u);
  EXPECT_EQ(a.pair_list().rolling_damping.size(), rolls && !hertz ? np : 0u);
  EXPECT_EQ(a.pair_list().rolling.size(), rolling != RollingModel::none ? a.pair_list().pairs.size() : 0u);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vy, b.particles().vy);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
  EXPECT_EQ(a.particles().fx, b.particles().fx);
  EXPECT_EQ(a.particles().tz, b.particles().tz);
}

TEST_P(SceneLanes, BlockedKernelMatchesScalarRowsPaperLaw) {
  expect_blocked_kernel_matches_scalar(ContactLaw::linear, 1, GetParam());
}
TEST_P(SceneLanes, BlockedKernelMatchesScalarRowsPeerLaw) {
  expect_blocked_kernel_matches_scalar(ContactLaw::peer_linear, 1, GetParam());
}
TEST_P(SceneLanes, BlockedKernelMatchesScalarRowsHertzMindlin) {
  expect_blocked_kernel_matches_scalar(ContactLaw::hertz_mindlin, 1, GetParam());
}
TEST_P(SceneLanes, BlockedKernelMatchesScalarRowsRollingResistance) {
  expect_blocked_kernel_matches_scalar(ContactLaw::linear, 1, GetParam(), 2500, RollingModel::sds);
  expect_blocked_kernel_matches_scalar(ContactLaw::hertz_mindlin, 1, GetParam(), 2500, RollingModel::sds);
}
// The per-pair constants follow the law's parameters: changed through settings() between steps,
// the next step recomputes them (the rolling dashpot's coefficient, 2 zeta sqrt(k_r m*)).
TEST(Scene, PairConstantsFollowTheLawParameters) {
  Scene s = compressed_cloud(1);
  s.settings().rolling = RollingModel::sds;
  s.settings().params.rolling_friction = 0.1;
  for (int k = 0; k < 200; ++k) s.step(false);
  s.settings().params.rolling_damping_ratio = 0.7;
  s.settings().params.young_pa *= 2.0;
  s.step(false);
  const PairList& pl = s.pair_list();
  const Particles& p = s.particles();
  const LawParams& prm = s.settings().params;
  ASSERT_EQ(pl.rolling_damping.size(), pl.pairs.size());
  ASSERT_GT(pl.pairs.size(), 0u);
  for (std::size_t q = 0; q < pl.pairs.size(); ++q) {
    const std::uint32_t i = pl.pairs[q].i, j = pl.pairs[q].j;
    const double kn = normal_stiffness_n_per_m(ContactLaw::linear, prm, p.radius[i], p.radius[j], 0.0);
    const double meff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    ASSERT_EQ(pl.rolling_damping[q], 0.7 * 2.0 * std::sqrt(prm.rolling_stiffness_ratio * kn * meff)) << q;
    ASSERT_EQ(pl.reduced_radius[q], p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j])) << q;
  }
}

TEST_P(SceneLanes, BlockedKernelMatchesScalarRowsTwoThreads) {
  expect_blocked_kernel_matches_scalar(ContactLaw::linear, 2, GetParam(), 2000);
  expect_blocked_kernel_matches_scalar(ContactLaw::peer_linear, 2, GetParam(), 2000);
  expect_blocked_kernel_matches_scalar(ContactLaw::hertz_mindlin, 2, GetParam(), 2000, RollingModel::sds);
}

// The blocked kernel reads a copy of the kinematics that the integration keeps current; a change
// made through particles() between steps must reach it (the scalar kernel reads the arrays).
TEST_P(SceneLanes, ParticleChangesBetweenStepsReachTheBlockedKernel) {
  Scene a = compressed_cloud(1, 5, GetParam()), b = compressed_cloud(1);
  a.settings().pair_kernel = PairKernel::blocked;
  b.settings().pair_kernel = PairKernel::scalar;
  for (int k = 0; k < 2500; ++k) {  // into contact
    a.step(false);
    b.step(false);
  }
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 100; ++k) {
      a.step(false);
      b.step(false);
    }
    b.step(true);
    a.step(false);
    ASSERT_GT(b.last_measure().contacts, 0);
    for (Scene* s : {&a, &b}) {
      Particles& p = s->particles();
      for (std::size_t i = 0; i < p.size(); i += 7) {
        p.vx[i] += 0.01 * (round + 1);
        p.wz[i] -= 50.0;
      }
    }
  }
  for (int k = 0; k < 300; ++k) {
    a.step(false);
    b.step(false);
  }
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
}

// A radius and a mass changed between steps (through the mutable particles()) reach the pair
// constants of every kernel at the next step. The AVX-512 lanes form R*, m* and the rolling
// dashpot from the particles themselves; the other kernels read the pair list's caches, so a cache
// kept from the list build would both split the kernels and run the old radius.
TEST_P(SceneLanes, RadiusAndMassChangesReachThePairConstants) {
  const std::pair<ContactLaw, RollingModel> laws[] = {{ContactLaw::linear, RollingModel::sds},
                                                      {ContactLaw::hertz_mindlin, RollingModel::sds},
                                                      {ContactLaw::peer_linear, RollingModel::none}};
  for (const auto& [law, rolling] : laws) {
    SCOPED_TRACE(to_string(law));
    const auto make = [&, law = law, rolling = rolling](PairKernel kernel) {
      Scene s = compressed_cloud(1, 5, GetParam());
      s.settings().law = law;
      s.settings().rolling = rolling;
      s.settings().params.rolling_friction = 0.1;
      if (law == ContactLaw::peer_linear) {
        s.settings().params.kn_n_per_m = 1450.0;
        s.settings().params.gamma_n_per_s = 2e6;
      }
      s.settings().pair_kernel = kernel;
      return s;
    };
    Scene a = make(PairKernel::blocked), b = make(PairKernel::scalar);
    for (int k = 0; k < 2500; ++k) {  // into contact
      a.step(false);
      b.step(false);
    }
    for (Scene* s : {&a, &b}) {
      Particles& p = s->particles();
      for (std::size_t i = 0; i < p.size(); i += 5) {
        p.radius[i] *= 1.005;
        p.inv_mass[i] /= 1.005 * 1.005 * 1.005;
      }
    }
    a.step(false);
    b.step(false);
    const PairList& pl = b.pair_list();
    const Particles& p = b.particles();
    const std::size_t np = pl.pairs.size();
    ASSERT_GT(np, 0u);
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t i = pl.pairs[q].i, j = pl.pairs[q].j;
      if (pl.reduced_radius.size() == np) {
        ASSERT_EQ(pl.reduced_radius[q], p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j])) << "pair " << q;
      }
      if (pl.reduced_mass.size() == np) {
        ASSERT_EQ(pl.reduced_mass[q], 1.0 / (p.inv_mass[i] + p.inv_mass[j])) << "pair " << q;
      }
    }
    EXPECT_EQ(pl.reduced_radius.size(), rolling != RollingModel::none || law == ContactLaw::hertz_mindlin ? np : 0u);
    for (int k = 0; k < 300; ++k) {
      a.step(false);
      b.step(false);
    }
    ASSERT_GT(b.pair_list().pairs.size(), 0u);
    EXPECT_EQ(a.particles().x, b.particles().x);
    EXPECT_EQ(a.particles().wz, b.particles().wz);
  }
}

// A row longer than a block (kBlock pairs) runs the scalar rows inside the blocked kernel: its
// measuring sums continue the block's chain in pair order, so a measured blocked step still gives
// the scalar rows' sums bit for bit. A wide Verlet skin makes rows that long.
TEST_P(SceneLanes, MeasuredBlockedStepWithRowsLongerThanABlock) {
  CloudSpec spec;
  spec.particles = 1200;
  spec.solid_fraction = 0.44;
  spec.seed = 11;
  const Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  const auto make = [&](PairKernel kernel, Simd simd) {
    SceneSettings set;
    set.simd = simd;
    set.pair_kernel = kernel;
    set.neighbor.skin_m = 0.2e-3;
    Packing p = pk;
    Scene s(std::move(p.particles), p.cell, set);
    s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
    return s;
  };
  Scene a = make(PairKernel::blocked, GetParam()), b = make(PairKernel::scalar, Simd::automatic);
  a.step(true);
  b.step(true);
  const std::vector<std::uint32_t>& first = a.pair_list().first;
  std::uint32_t longest = 0, short_rows = 0;
  for (std::size_t i = 0; i + 1 < first.size(); ++i) {
    longest = std::max(longest, first[i + 1] - first[i]);
    short_rows += first[i + 1] - first[i] <= detail::kBlock ? 1u : 0u;
  }
  ASSERT_GT(longest, detail::kBlock) << "no row longer than a block: widen the skin";
  ASSERT_GT(short_rows, 0u);
  const int compared =
      testing::step_comparing_measures(a, b, 400, 5, [](const StepMeasure& m) { return m.contacts > 0; });
  if (HasFailure()) return;
  EXPECT_GT(compared, 10);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().wz, b.particles().wz);
}

TEST_P(SceneLanes, ScalarAndBlockedDryKernelsAgree) {
  Scene a = compressed_cloud(1), b = compressed_cloud(1, 5, GetParam());
  a.settings().pair_kernel = PairKernel::scalar;
  b.settings().pair_kernel = PairKernel::blocked;
  for (int k = 0; k < 2500; ++k) {
    a.step(false);
    b.step(false);
  }
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().wy, b.particles().wy);
}

INSTANTIATE_TEST_SUITE_P(Lanes, SceneLanes, ::testing::Values(Simd::sse2, Simd::avx2, Simd::avx512),
                         [](const ::testing::TestParamInfo<Simd>& i) { return std::string(to_string(i.param)); });

// A scene asked for lanes its CPU lacks is refused, naming them; automatic resolves to lanes it has.
TEST(Scene, LanesTheCpuLacksAreRefused) {
  EXPECT_TRUE(cpu_supports(compressed_cloud(1).simd()));
  EXPECT_NE(compressed_cloud(1).simd(), Simd::automatic);
  EXPECT_EQ(parse_simd("avx2"), Simd::avx2);
  EXPECT_EQ(parse_simd("neon"), std::nullopt);
  if (cpu_supports(Simd::avx512)) GTEST_SKIP() << "this CPU has every lane set: no refusal to check";
  for (Simd s : {Simd::avx2, Simd::avx512}) {
    if (cpu_supports(s)) continue;
    try {
      compressed_cloud(1, 5, s);
      ADD_FAILURE() << "a scene with " << to_string(s) << " lanes was built on a CPU without them";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(to_string(s)), std::string::npos) << e.what();
    }
  }
}

// The step's sums run in an order fixed by the pair list's chunks, never by the thread count:
// 1, 2, 3 and 5 threads (5 > the 4 chunks) follow the same trajectory bit for bit, and measure the
// same stresses, energies and unbalanced forces, with blocked (fused) and scalar dry steps,
// rebuilds and a sheared cell.
void expect_same_bits_on_any_thread_count(ContactLaw law, PairKernel kernel,
                                         RollingModel rolling = RollingModel::none) {
  const auto make = [&](int threads) {
    Scene s = compressed_cloud(threads);
    s.settings().law = law;
    s.settings().rolling = rolling;
    s.settings().params.rolling_friction = 0.1;
    s.settings().pair_kernel = kernel;
    s.settings().particles_per_chunk = 64;  // 300 particles: 4 chunks
    Eigen::Matrix3d l = -500.0 * Eigen::Matrix3d::Identity();
    l(0, 1) = 300.0;
    s.cell().set_velocity_gradient(l);
    return s;
  };
  Scene one = make(1);
  std::vector<Scene> many;
  for (int t : {2, 3, 5}) many.push_back(make(t));
  for (int k = 0; k < 2400; ++k) {
    const bool measure = k % 50 == 49;
    one.step(measure);
    for (Scene& s : many) s.step(measure);
    if (!measure) continue;
    for (const Scene& s : many) {
      const StepMeasure &a = one.last_measure(), &b = s.last_measure();
      ASSERT_EQ(a.contacts, b.contacts) << "step " << k << ", " << s.settings().threads << " threads";
      ASSERT_EQ(a.elastic_energy_j, b.elastic_energy_j) << "step " << k;
      ASSERT_EQ(a.net_force_sum_n, b.net_force_sum_n) << "step " << k;
      ASSERT_EQ(a.contact_force_sum_n, b.contact_force_sum_n) << "step " << k;
      ASSERT_EQ(stress_pa(one, ForceType::kContact), stress_pa(s, ForceType::kContact)) << "step " << k;
    }
  }
  ASSERT_GT(one.last_measure().contacts, 0);
  EXPECT_GT(one.pair_list().rebuild_count, 2);
  for (const Scene& s : many) {
    EXPECT_EQ(one.particles().x, s.particles().x) << s.settings().threads << " threads";
    EXPECT_EQ(one.particles().vy, s.particles().vy) << s.settings().threads << " threads";
    EXPECT_EQ(one.particles().wz, s.particles().wz) << s.settings().threads << " threads";
    EXPECT_EQ(one.particles().fx, s.particles().fx) << s.settings().threads << " threads";
  }
}

TEST(Scene, SameBitsOnAnyThreadCountBlockedKernel) {
  expect_same_bits_on_any_thread_count(ContactLaw::linear, PairKernel::blocked);
  expect_same_bits_on_any_thread_count(ContactLaw::peer_linear, PairKernel::blocked);
}
TEST(Scene, SameBitsOnAnyThreadCountScalarKernel) {
  expect_same_bits_on_any_thread_count(ContactLaw::linear, PairKernel::scalar);
}
TEST(Scene, SameBitsOnAnyThreadCountHertzMindlinWithRolling) {
  expect_same_bits_on_any_thread_count(ContactLaw::hertz_mindlin, PairKernel::blocked, RollingModel::sds);
}

// With the default decomposition a small scene is one chunk: its second thread has no rows, and
// the bits are those of one thread.
TEST(Scene, OneAndTwoThreadsAgreeOnForces) {
  Scene a = compressed_cloud(1), b = compressed_cloud(2);
  for (int k = 0; k < 1500; ++k) {
    a.step(false);
    b.step(false);
  }
  a.step(true);
  b.step(true);
  EXPECT_EQ(a.last_measure().contacts, b.last_measure().contacts);
  EXPECT_EQ(stress_pa(a, ForceType::kContact), stress_pa(b, ForceType::kContact));
  EXPECT_EQ(a.particles().x, b.particles().x);
}

// Pair forces are equal and opposite: the net force over all particles vanishes.
TEST(Scene, NetForceSumsToZero) {
  Scene s = compressed_cloud(2);
  for (int k = 0; k < 2000; ++k) s.step(false);
  s.step(true);
  const Particles& p = s.particles();
  double sx = 0, sy = 0, sz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sx += p.fx[i];
    sy += p.fy[i];
    sz += p.fz[i];
  }
  const double scale = s.last_measure().contact_force_sum_n;
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(std::abs(sx) + std::abs(sy) + std::abs(sz), 1e-12 * scale);
}

// Sorting permutes particles but keeps ids, and results are independent of sorting up to rounding.
TEST(Scene, SpatialSortingKeepsIdentity) {
  Scene s = compressed_cloud(1);
  for (int k = 0; k < 3000; ++k) s.step(false);
  std::vector<bool> seen(s.particles().size(), false);
  for (auto id : s.particles().id) {
    ASSERT_LT(id, seen.size());
    EXPECT_FALSE(seen[id]);
    seen[id] = true;
  }
  EXPECT_GT(s.pair_list().rebuild_count, 1);
}

}  // namespace
}  // namespace pendular::dem

namespace pendular::dem {
namespace {

// The per-scene interaction range widens the list: a pair 0.3 R apart (beyond contact) is listed
// with range_factor 0.4 and not with 0 (same skin). A capillary law will rely on this.
TEST(Scene, InteractionRangeFactorWidensPairList) {
  const double r = 25e-6, gap = 0.3 * r;
  for (double factor : {0.0, 0.4}) {
    Particles p;
    p.add(0.2e-3, 0.2e-3, 0.2e-3, r, 2650.0);
    p.add(0.2e-3 + 2 * r + gap, 0.2e-3, 0.2e-3, r, 2650.0);
    SceneSettings set;
    set.neighbor.skin_m = 0.1 * r;
    set.neighbor.range_factor = factor;
    Scene s(std::move(p), PeriodicCell::box(0.5e-3, 0.5e-3, 0.5e-3), set);
    EXPECT_EQ(s.pair_list().pairs.size(), factor > 0 ? 1u : 0u) << "range factor " << factor;
    s.step(true);
    EXPECT_EQ(s.last_measure().contacts, 0);  // dry law: no force at a distance
  }
}

}  // namespace
}  // namespace pendular::dem
