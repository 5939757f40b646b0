// Isotropic compaction to a target mean stress.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dem/measurements.h"
#include "experiments/isotropic.h"

namespace pendular::experiments {
namespace {

IsotropicSpec small_spec() {
  IsotropicSpec s;
  s.sample.particles = 400;
  s.sample.seed = 3;
  s.pressure_pa = 10e3;
  s.threads = 1;  // 2-thread determinism is covered in dem_tests; keep CI fast on a busy host
  return s;
}

TEST(IsotropicCompaction, ReachesTargetMeanStressWithinOnePercent) {
  NullObserver obs;
  const IsotropicResult r = run_isotropic(small_spec(), obs);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.p_pa, 10e3, 0.01 * 10e3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.stress_pa(k, k), 10e3, 0.02 * 10e3);
  EXPECT_LE(r.unbalanced, 0.02);
  EXPECT_GT(r.coordination, 2.0);
  EXPECT_GT(r.porosity, 0.3);
  EXPECT_LT(r.porosity, 0.5);
  // The returned scene is the prepared state, at rest: its own measurement agrees.
  ASSERT_NE(r.scene, nullptr);
  EXPECT_NEAR(dem::mean_stress_pa(dem::total_stress_pa(*r.scene)), r.p_pa, 1e-9 * r.p_pa);
  EXPECT_GT(r.timestep_s, 0.0);
  EXPECT_LT(r.timestep_s, r.critical_timestep_s);
}

TEST(IsotropicCompaction, LowerCompactionFrictionGivesDenserSample) {
  NullObserver obs;
  IsotropicSpec a = small_spec(), b = small_spec();
  a.sample.particles = b.sample.particles = 300;
  a.preset = Preparation::custom;
  a.compaction_friction_deg = 30.0;
  b.preset = Preparation::custom;
  b.compaction_friction_deg = 0.0;
  const IsotropicResult ra = run_isotropic(a, obs), rb = run_isotropic(b, obs);
  ASSERT_TRUE(ra.converged && rb.converged);
  EXPECT_LT(rb.porosity, ra.porosity - 0.01);
}

TEST(IsotropicCompaction, SameSeedSameSample) {
  NullObserver obs;
  const IsotropicResult a = run_isotropic(small_spec(), obs), b = run_isotropic(small_spec(), obs);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.porosity, b.porosity);
  EXPECT_EQ(a.p_pa, b.p_pa);
}

class CancelAfterFirst final : public Observer {
 public:
  void on_progress(const Progress&) override { ++calls; }
  bool cancel_requested() override { return calls > 0; }
  int calls = 0;
};

class ProgressLog final : public Observer {
 public:
  void on_progress(const Progress& p) override { log.push_back({p.fraction, p.p_pa}); }
  std::vector<std::pair<double, double>> log;  // (fraction, p)
};

// Progress through a compaction: half for the stress reaching its target, half for the unbalanced
// force settling (log scale), so it keeps moving after p arrives instead of sitting there.
TEST(IsotropicCompaction, ProgressMovesUntilTheSampleSettles) {
  ProgressLog obs;
  const IsotropicSpec spec = small_spec();
  const IsotropicResult r = run_isotropic(spec, obs);
  ASSERT_TRUE(r.converged);
  ASSERT_GE(obs.log.size(), 2u);
  for (const auto& [f, p] : obs.log) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  EXPECT_LT(obs.log.front().first, 0.5) << "the loose cloud: p far below the target, nothing settled";
  // At convergence p is within the tolerance and the unbalanced force at its threshold.
  EXPECT_GE(obs.log.back().first, 0.5 * (1 - spec.stress_tolerance) + 0.5);
  // Once p is at the target, the reports still differ while the sample settles.
  std::vector<double> at_target;
  for (const auto& [f, p] : obs.log)
    if (std::abs(p - spec.pressure_pa) <= spec.stress_tolerance * spec.pressure_pa) at_target.push_back(f);
  if (at_target.size() >= 2) {
    EXPECT_LT(at_target.front(), at_target.back());
  }
}

TEST(IsotropicCompaction, ObserverCanCancel) {
  CancelAfterFirst obs;
  const IsotropicResult r = run_isotropic(small_spec(), obs);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(obs.calls, 1);
  EXPECT_LE(r.steps, small_spec().check_interval + 1);
}

TEST(IsotropicCompaction, RejectsBadSpecNamingTheField) {
  NullObserver obs;
  IsotropicSpec s = small_spec();
  s.pressure_pa = -5;
  try {
    run_isotropic(s, obs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pressure"), std::string::npos);
  }
  s = small_spec();
  s.fluid.enabled = true;  // the wet law does not exist yet: refuse rather than run dry silently
  EXPECT_THROW(run_isotropic(s, obs), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::experiments
