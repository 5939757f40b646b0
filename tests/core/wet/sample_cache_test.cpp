// The prepared-sample cache of a triaxial test (experiments/prepared_sample.h, sample_cache.h): a
// run that starts from a stored sample gives the same bits as one that prepares it, tests that
// share their preparation share a key and no other test does, and a stored sample that cannot be
// used is a miss (prepared anew, stored over), never a wrong start.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

#include "dem/scene_io.h"
#include "experiments/csv.h"
#include "experiments/prepared_sample.h"
#include "experiments/runner.h"
#include "experiments/triaxial.h"

namespace pendular::experiments {
namespace {

// A cache in memory that counts what the protocol asked of it.
class MemoryCache final : public SampleCache {
 public:
  std::map<std::string, std::vector<std::uint8_t>> entries;
  int finds = 0, puts = 0, used = 0, damaged = 0;
  std::string last_damage;
  std::optional<std::vector<std::uint8_t>> find(const std::string& key) override {
    ++finds;
    auto it = entries.find(key);
    if (it == entries.end()) return std::nullopt;
    return it->second;
  }
  void put(const std::string& key, const std::vector<std::uint8_t>& bytes) override {
    ++puts;
    entries[key] = bytes;
  }
  void on_used(const std::string&) override { ++used; }
  void on_damaged(const std::string&, const std::string& why) override {
    ++damaged;
    last_damage = why;
  }
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every number the run reports (the series in full precision, the summary's values, the step
// counts) and a checksum of the final scene's whole state (dem/scene_io.h's bytes, which end with
// their FNV-1a 64): equal strings mean equal bits, and a difference stays readable.
std::string fingerprint(const TriaxialResult& r) {
  const std::filesystem::path csv = std::filesystem::temp_directory_path() /
                                    ("pendular_sample_cache_" + std::to_string(::getpid()) + ".csv");
  write_triaxial_csv(csv.string(), r.records);
  std::string out = slurp(csv);
  std::filesystem::remove(csv);
  char buf[1024];
  const TriaxialSummary& s = r.summary;
  const IsotropicResult& p = r.preparation;
  std::snprintf(buf, sizeof buf,
                "%a %a %a %a %a %a %a %a %a %a %a %a | %a %a %a %a %a %a %d | %a %a %lld %lld %lld %lld %d\n",
                s.peak_q_pa, s.peak_p_pa, s.strain_at_peak, s.phi_peak_deg, s.residual_q_pa, s.residual_p_pa,
                s.phi_residual_deg, s.max_lateral_error, s.eta_cont_peak, s.p_cont_at_peak_pa, s.q_cont_at_peak_pa,
                s.strain_at_cont_peak, p.porosity, p.p_pa, p.coordination, p.unbalanced, p.timestep_s,
                p.critical_timestep_s, p.converged ? 1 : 0, r.porosity_initial, r.wet_initial.saturation,
                static_cast<long long>(p.steps), static_cast<long long>(r.stabilisation_steps),
                static_cast<long long>(r.loading_steps), static_cast<long long>(r.steps), r.completed ? 1 : 0);
  const std::vector<std::uint8_t> state = dem::serialize_scene_state(p.scene->state());
  std::uint64_t checksum = 0;
  for (int i = 0; i < 8; ++i) checksum |= static_cast<std::uint64_t>(state[state.size() - 8 + i]) << (8 * i);
  return out + buf + "final state " + std::to_string(state.size()) + " bytes, FNV-1a " + std::to_string(checksum);
}

TriaxialSpec small_wet_triaxial() {
  TriaxialSpec t;
  t.preparation.sample.particles = 250;
  t.preparation.sample.seed = 11;
  t.preparation.sample.particles_per_chunk = 96;  // 3 chunks
  t.confining_pa = 20e3;
  t.max_axial_strain = 0.004;
  t.record_strain_interval = 0.0005;
  t.fluid.enabled = true;
  t.fluid.suction_pa = 20e3;
  t.fluid.contact_angle_deg = 20;
  t.wetting = Wetting::before_loading;
  return t;
}

std::string key_of(const TriaxialSpec& t) {
  const auto k = prepared_sample_key(t);
  return k ? k->hex : std::string("none");
}

TEST(SampleCache, RunFromTheCacheIsBitIdenticalToAFreshRun) {
  NullObserver obs;
  const TriaxialSpec t = small_wet_triaxial();
  const TriaxialResult plain = run_triaxial(t, obs);  // no cache: as before the cache existed
  ASSERT_TRUE(plain.completed);
  ASSERT_GT(plain.stabilisation_steps, 0);  // the stabilisation is inside the cached state
  ASSERT_GT(plain.wet_initial.saturation, 0.0);
  EXPECT_TRUE(plain.prepared_sample.empty());

  MemoryCache cache;
  const TriaxialResult fresh = run_triaxial(t, obs, &cache);
  EXPECT_EQ(fresh.prepared_sample, "fresh");
  EXPECT_EQ(cache.puts, 1);
  ASSERT_EQ(cache.entries.count(key_of(t)), 1u);

  const TriaxialResult hit = run_triaxial(t, obs, &cache);
  EXPECT_EQ(hit.prepared_sample, "cached");
  EXPECT_EQ(hit.prepared_sample_key, key_of(t));
  EXPECT_EQ(cache.used, 1);
  EXPECT_EQ(cache.puts, 1);  // a hit stores nothing
  EXPECT_EQ(cache.damaged, 0);

  const std::string want = fingerprint(plain);
  EXPECT_EQ(fingerprint(fresh), want);
  EXPECT_EQ(fingerprint(hit), want);
}

TEST(SampleCache, AnotherContactAngleAndTheDryTestShareThePreparation) {
  NullObserver obs;
  MemoryCache cache;
  TriaxialSpec a = small_wet_triaxial();
  ASSERT_EQ(run_triaxial(a, obs, &cache).prepared_sample, "fresh");
  TriaxialSpec b = a;
  b.fluid.contact_angle_deg = 50;
  const TriaxialResult from_cache = run_triaxial(b, obs, &cache);
  EXPECT_EQ(from_cache.prepared_sample, "cached");
  EXPECT_EQ(fingerprint(from_cache), fingerprint(run_triaxial(b, obs)));
  // The dry test of the same sample starts from the same state (that is what before_loading means).
  TriaxialSpec dry = a;
  dry.fluid = FluidSpec{};
  const TriaxialResult dry_hit = run_triaxial(dry, obs, &cache);
  EXPECT_EQ(dry_hit.prepared_sample, "cached");
  EXPECT_EQ(fingerprint(dry_hit), fingerprint(run_triaxial(dry, obs)));
  EXPECT_EQ(cache.puts, 1);
}

TEST(SampleCache, AnotherSigma3OrSeedMisses) {
  NullObserver obs;
  MemoryCache cache;
  TriaxialSpec a = small_wet_triaxial();
  ASSERT_EQ(run_triaxial(a, obs, &cache).prepared_sample, "fresh");
  TriaxialSpec sigma = a;
  sigma.confining_pa = 10e3;
  EXPECT_EQ(run_triaxial(sigma, obs, &cache).prepared_sample, "fresh");
  TriaxialSpec seed = a;
  seed.preparation.sample.seed = 12;
  EXPECT_EQ(run_triaxial(seed, obs, &cache).prepared_sample, "fresh");
  EXPECT_EQ(cache.puts, 3);
  EXPECT_EQ(cache.entries.size(), 3u);
  EXPECT_EQ(cache.used, 0);
}

TEST(SampleCache, KeyHoldsWhatDeterminesTheSampleAndNothingElse) {
  const TriaxialSpec base = small_wet_triaxial();
  const std::string k = key_of(base);
  ASSERT_EQ(k.size(), 16u);
  EXPECT_EQ(key_of(base), k) << "stable";
  // Each of these changes the prepared state: a different key.
  std::vector<std::pair<const char*, TriaxialSpec>> differ;
  const auto vary = [&](const char* what, auto change) {
    TriaxialSpec t = base;
    change(t);
    differ.emplace_back(what, t);
  };
  vary("sigma3", [](TriaxialSpec& t) { t.confining_pa = 20001; });
  vary("seed", [](TriaxialSpec& t) { t.preparation.sample.seed = 12; });
  vary("particles", [](TriaxialSpec& t) { t.preparation.sample.particles = 251; });
  vary("chunking", [](TriaxialSpec& t) { t.preparation.sample.particles_per_chunk = 95; });
  vary("cloud", [](TriaxialSpec& t) { t.preparation.sample.cloud_solid_fraction = 0.26; });
  vary("psd", [](TriaxialSpec& t) { t.preparation.sample.psd_curve = {{4e-5, 0.0}, {9e-5, 1.0}}; });
  vary("loading friction", [](TriaxialSpec& t) { t.preparation.material.friction_deg = 29; });
  vary("young", [](TriaxialSpec& t) { t.preparation.material.young_pa = 49e6; });
  vary("law", [](TriaxialSpec& t) { t.preparation.material.contact_law = dem::ContactLaw::hertz_mindlin; });
  vary("rolling", [](TriaxialSpec& t) { t.preparation.material.rolling_friction = 0.1; });
  vary("timestep", [](TriaxialSpec& t) { t.preparation.material.timestep_safety = 0.4; });
  vary("damping", [](TriaxialSpec& t) { t.preparation.material.local_damping = 0.3; });
  vary("preset", [](TriaxialSpec& t) { t.preparation.preset = Preparation::dense; });
  vary("tolerance", [](TriaxialSpec& t) { t.preparation.stress_tolerance = 0.02; });
  vary("unbalanced", [](TriaxialSpec& t) { t.preparation.unbalanced_threshold = 0.02; });
  vary("inertial cap", [](TriaxialSpec& t) { t.preparation.max_inertial_number = 1e-2; });
  vary("check interval", [](TriaxialSpec& t) { t.preparation.check_interval = 50; });
  vary("max steps", [](TriaxialSpec& t) { t.preparation.max_steps = 1000; });
  for (const auto& [what, t] : differ) EXPECT_NE(key_of(t), k) << what;
  // These do not: the same key.
  std::vector<std::pair<const char*, TriaxialSpec>> same;
  const auto keep = [&](const char* what, auto change) {
    TriaxialSpec t = base;
    change(t);
    same.emplace_back(what, t);
  };
  keep("threads", [](TriaxialSpec& t) { t.threads = 2; });
  keep("lanes", [](TriaxialSpec& t) { t.preparation.sample.simd = dem::Simd::sse2; });
  keep("theta", [](TriaxialSpec& t) { t.fluid.contact_angle_deg = 60; });
  keep("suction", [](TriaxialSpec& t) { t.fluid.suction_pa = 5e3; });
  keep("dry", [](TriaxialSpec& t) { t.fluid = FluidSpec{}; });
  keep("strain", [](TriaxialSpec& t) { t.max_axial_strain = 0.1; });
  keep("rate", [](TriaxialSpec& t) { t.inertial_number = 2e-3; });
  keep("records", [](TriaxialSpec& t) { t.record_strain_interval = 0.01; });
  keep("ignored pressure", [](TriaxialSpec& t) { t.preparation.pressure_pa = 1; });  // sigma3 overrides it
  for (const auto& [what, t] : same) EXPECT_EQ(key_of(t), k) << what;
  // A wet compaction depends on the liquid: not shared, no key.
  TriaxialSpec wet_compaction = base;
  wet_compaction.wetting = Wetting::during_compaction;
  EXPECT_EQ(key_of(wet_compaction), "none");
}

TEST(SampleCache, UnusableEntryIsAMissAndIsReplaced) {
  NullObserver obs;
  const TriaxialSpec t = small_wet_triaxial();
  MemoryCache cache;
  ASSERT_EQ(run_triaxial(t, obs, &cache).prepared_sample, "fresh");
  const std::string key = key_of(t);
  const std::vector<std::uint8_t> good = cache.entries.at(key);
  const std::string want = fingerprint(run_triaxial(t, obs, &cache));

  // One flipped byte (checksum), a truncated blob, bytes of another format, and the sound sample of
  // another spec stored under this key (a hash collision): each is a miss, prepared anew.
  std::vector<std::pair<const char*, std::vector<std::uint8_t>>> bad;
  auto flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  bad.emplace_back("flipped byte", flipped);
  bad.emplace_back("truncated", std::vector<std::uint8_t>(good.begin(), good.begin() + good.size() / 3));
  bad.emplace_back("not a sample", std::vector<std::uint8_t>{1, 2, 3});
  TriaxialSpec other = t;
  other.preparation.sample.seed = 12;
  MemoryCache other_cache;
  run_triaxial(other, obs, &other_cache);
  bad.emplace_back("another spec", other_cache.entries.at(key_of(other)));
  for (const auto& [what, bytes] : bad) {
    cache.entries[key] = bytes;
    const int damaged = cache.damaged, puts = cache.puts;
    const TriaxialResult r = run_triaxial(t, obs, &cache);
    EXPECT_EQ(r.prepared_sample, "fresh") << what;
    EXPECT_EQ(cache.damaged, damaged + 1) << what;
    EXPECT_EQ(cache.puts, puts + 1) << what << ": stored over";
    EXPECT_EQ(cache.entries.at(key), good) << what << ": the fresh sample is the same bytes";
    EXPECT_EQ(fingerprint(r), want) << what;
  }
  EXPECT_NE(cache.last_damage.find("another spec"), std::string::npos) << cache.last_damage;
}

TEST(SampleCache, RunExperimentPassesTheCacheToTriaxialTests) {
  NullObserver obs;
  MemoryCache cache;
  const ExperimentSpec spec = small_wet_triaxial();
  EXPECT_EQ(run_experiment(spec, obs, &cache).prepared_sample, "fresh");
  const RunResult hit = run_experiment(spec, obs, &cache);
  EXPECT_EQ(hit.prepared_sample, "cached");
  EXPECT_EQ(hit.prepared_sample_key, key_of(std::get<TriaxialSpec>(spec)));
}

}  // namespace
}  // namespace pendular::experiments
