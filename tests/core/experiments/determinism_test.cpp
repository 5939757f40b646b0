// Same spec, same result: the protocols' measurements, servos and records are bit-identical on
// any thread count (the step's sums run in an order fixed by the pair list's chunks, not by the
// threads) and on every SIMD width the CPU has. Small samples are cut into several chunks
// (SampleSpec::particles_per_chunk) so that the threads really split the pair phase.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../../common/platform.h"
#include "experiments/csv.h"
#include "experiments/isotropic.h"
#include "experiments/triaxial.h"

namespace pendular::experiments {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every number of a triaxial result that the summary and the series report, in full precision.
std::string fingerprint(const TriaxialResult& r) {
  const std::filesystem::path csv = std::filesystem::temp_directory_path() /
                                    ("pendular_determinism_" + std::to_string(::getpid()) + ".csv");
  write_triaxial_csv(csv.string(), r.records);
  std::string out = slurp(csv);
  std::filesystem::remove(csv);
  char buf[512];
  const TriaxialSummary& s = r.summary;
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %lld %lld %lld\n",
                s.peak_q_pa, s.peak_p_pa, s.strain_at_peak, s.phi_peak_deg, s.residual_q_pa, s.eta_cont_peak,
                r.porosity_initial, r.contacts_per_particle, r.wet_initial.saturation, r.preparation.porosity,
                static_cast<long long>(r.stabilisation_steps), static_cast<long long>(r.loading_steps),
                static_cast<long long>(r.steps));
  return out + buf;
}

std::string fingerprint(const IsotropicResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %lld %.17g", r.porosity, r.p_pa, r.coordination,
                r.unbalanced, r.wet.saturation, static_cast<long long>(r.steps), r.scene->particles().x[7]);
  return buf;
}

IsotropicSpec small_isotropic() {
  IsotropicSpec s;
  s.sample.particles = 400;
  s.sample.seed = 4;
  s.sample.particles_per_chunk = 128;  // 3 chunks
  s.pressure_pa = 20e3;
  s.preset = Preparation::custom;
  s.compaction_friction_deg = 2;
  return s;
}

TriaxialSpec small_triaxial(bool wet) {
  TriaxialSpec t;
  t.preparation = small_isotropic();
  t.confining_pa = 20e3;
  t.max_axial_strain = 0.004;
  t.record_strain_interval = 0.0005;
  if (wet) {
    t.fluid.enabled = true;
    t.fluid.suction_pa = 20e3;
    t.fluid.contact_angle_deg = 20;
  }
  return t;
}

TEST(Determinism, IsotropicSameBitsOnOneTwoAndThreeThreads) {
  NullObserver obs;
  std::string first;
  for (int threads : {1, 2, 3}) {
    IsotropicSpec s = small_isotropic();
    s.threads = threads;
    const IsotropicResult r = run_isotropic(s, obs);
    ASSERT_TRUE(r.converged);
    if (threads == 1) {
      first = fingerprint(r);
    } else {
      EXPECT_EQ(fingerprint(r), first) << threads << " threads; " << pendular::testing::platform();
    }
  }
}

void expect_triaxial_same_bits(bool wet) {
  NullObserver obs;
  std::string first;
  for (int threads : {1, 2}) {
    TriaxialSpec t = small_triaxial(wet);
    t.threads = threads;
    const TriaxialResult r = run_triaxial(t, obs);
    ASSERT_TRUE(r.completed);
    ASSERT_GE(r.records.size(), 6u);
    if (wet) {
      ASSERT_GT(r.wet_initial.saturation, 0.0);
    }
    if (threads == 1) {
      first = fingerprint(r);
    } else {
      EXPECT_EQ(fingerprint(r), first) << threads << " threads; " << pendular::testing::platform();
    }
  }
  // Every lane width the CPU has gives those bits too.
  for (dem::Simd simd : {dem::Simd::sse2, dem::Simd::avx2, dem::Simd::avx512}) {
    if (!dem::cpu_supports(simd)) {
      std::printf("skipping %s lanes: this CPU has none\n", dem::to_string(simd));
      continue;
    }
    TriaxialSpec t = small_triaxial(wet);
    t.preparation.sample.simd = simd;
    t.threads = 2;
    EXPECT_EQ(fingerprint(run_triaxial(t, obs)), first) << dem::to_string(simd) << " lanes; "
                                                        << pendular::testing::platform();
  }
}

TEST(Determinism, DryTriaxialSameBitsOnAnyThreadCountAndLanes) { expect_triaxial_same_bits(false); }

#if PENDULAR_EXPERIMENTS_WET
TEST(Determinism, WetTriaxialSameBitsOnAnyThreadCountAndLanes) { expect_triaxial_same_bits(true); }
#endif

}  // namespace
}  // namespace pendular::experiments
