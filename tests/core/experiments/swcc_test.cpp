// SWCC along suction paths (paper Section 3.2, Fig. 9; Section 4.2, Eq. 18) on small samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "experiments/swcc.h"

namespace pendular::experiments {
namespace {

using capillary::MeniscusMode;

SwccSpec small_spec(double theta_deg, MeniscusMode mode, std::vector<double> suctions_pa) {
  SwccSpec s;
  s.preparation.sample.particles = 250;
  s.preparation.sample.seed = 4;
  s.pressure_pa = 10e3;
  s.threads = 1;
  s.fluid.enabled = true;
  s.fluid.contact_angle_deg = theta_deg;
  s.fluid.surface_tension_n_per_m = 0.073;
  s.fluid.menisci = mode;
  s.suctions_pa = std::move(suctions_pa);
  return s;
}

const std::vector<double> kDrying = {2e3, 5e3, 20e3};   // increasing suction
const std::vector<double> kWetting = {20e3, 5e3, 2e3};  // decreasing suction

// Each configuration runs once per test binary (the tests compare them).
const SwccResult& run_cached(double theta_deg, MeniscusMode mode, const std::vector<double>& path) {
  static std::map<std::tuple<double, int, std::vector<double>>, SwccResult> cache;
  const auto key = std::make_tuple(theta_deg, static_cast<int>(mode), path);
  auto it = cache.find(key);
  if (it == cache.end()) {
    NullObserver obs;
    it = cache.emplace(key, run_swcc(small_spec(theta_deg, mode, path), obs)).first;
  }
  return it->second;
}

const SwccRecord& at(const SwccResult& r, double suction_pa) {
  for (const auto& x : r.records)
    if (x.suction_pa == suction_pa) return x;
  throw std::logic_error("no record at this suction");
}

TEST(Swcc, OneRecordPerSuctionInPathOrder) {
  const SwccResult& r = run_cached(0, MeniscusMode::all_admissible, kDrying);
  ASSERT_TRUE(r.completed);
  ASSERT_EQ(r.records.size(), kDrying.size());
  for (std::size_t i = 0; i < kDrying.size(); ++i) EXPECT_EQ(r.records[i].suction_pa, kDrying[i]);
  ASSERT_NE(r.preparation.bridge_table, nullptr);
  // One table for the whole path: it lists every suction of the path.
  EXPECT_EQ(r.preparation.bridge_table->spec().suctions_pa, (std::vector<double>{2e3, 5e3, 20e3}));
  EXPECT_GT(r.steps, r.preparation.steps);
}

TEST(Swcc, SaturationFallsAsSuctionRisesOnADryingPath) {
  const SwccResult& r = run_cached(0, MeniscusMode::all_admissible, kDrying);
  ASSERT_TRUE(r.completed);
  for (std::size_t i = 1; i < r.records.size(); ++i)
    EXPECT_LT(r.records[i].saturation, r.records[i - 1].saturation) << "at " << r.records[i].suction_pa << " Pa";
  EXPECT_GT(r.records.back().saturation, 0.0);
  EXPECT_LT(r.records.front().saturation, 1.0);
}

TEST(Swcc, SaturationRisesAsSuctionFallsOnAWettingPath) {
  const SwccResult& r = run_cached(0, MeniscusMode::contacts_only, kWetting);
  ASSERT_TRUE(r.completed);
  for (std::size_t i = 1; i < r.records.size(); ++i)
    EXPECT_GT(r.records[i].saturation, r.records[i - 1].saturation) << "at " << r.records[i].suction_pa << " Pa";
}

TEST(Swcc, PseudoDryingHoldsAtLeastThePseudoWettingWater) {
  const SwccResult& dry = run_cached(0, MeniscusMode::all_admissible, kDrying);
  const SwccResult& wetting = run_cached(0, MeniscusMode::contacts_only, kWetting);
  ASSERT_TRUE(dry.completed && wetting.completed);
  for (double u : kDrying) {
    EXPECT_GE(at(dry, u).saturation, at(wetting, u).saturation) << "at " << u << " Pa";
    EXPECT_GT(at(dry, u).menisci, at(wetting, u).menisci) << "separated pairs hold bridges too, at " << u << " Pa";
  }
}

TEST(Swcc, HigherContactAngleHoldsLessWater) {
  const SwccResult& t0 = run_cached(0, MeniscusMode::contacts_only, kWetting);
  const SwccResult& t60 = run_cached(60, MeniscusMode::contacts_only, kWetting);
  ASSERT_TRUE(t0.completed && t60.completed);
  for (double u : kWetting) EXPECT_LT(at(t60, u).saturation, at(t0, u).saturation) << "at " << u << " Pa";
}

TEST(Swcc, MeanTotalStressHeldAtEveryRecord) {
  for (const SwccResult* r : {&run_cached(0, MeniscusMode::all_admissible, kDrying),
                              &run_cached(0, MeniscusMode::contacts_only, kWetting),
                              &run_cached(60, MeniscusMode::contacts_only, kWetting)}) {
    ASSERT_TRUE(r->converged);
    for (const auto& x : r->records) {
      EXPECT_TRUE(x.converged);
      // The servo tolerance (1 %) at its last check, plus the record step taken at rest.
      EXPECT_NEAR(x.p_pa, 10e3, 0.015 * 10e3) << "at " << x.suction_pa << " Pa";
      EXPECT_GT(x.steps, 0);
      EXPECT_GT(x.coordination, 2.0);
      EXPECT_GT(x.porosity, 0.3);
      EXPECT_LT(x.porosity, 0.5);
    }
  }
}

TEST(Swcc, CapillaryStressSplitsIntoChiAndGamma) {
  const SwccResult& r = run_cached(0, MeniscusMode::all_admissible, kDrying);
  ASSERT_TRUE(r.completed);
  for (const auto& x : r.records) {
    EXPECT_LT(x.p_cap_pa, 0.0) << "tensile";
    EXPECT_LT(x.p_chi_pa, 0.0);
    EXPECT_LT(x.p_gamma_pa, 0.0);
    EXPECT_NEAR(x.p_chi_pa + x.p_gamma_pa, x.p_cap_pa, 1e-9 * std::abs(x.p_cap_pa));  // Eq. 18
    EXPECT_LT(x.p_cap_forces_pa, 0.0);
    EXPECT_GE(x.overlapping_menisci_fraction, 0.0);
    EXPECT_LE(x.overlapping_menisci_fraction, 1.0);
  }
}

TEST(Swcc, SameSeedSamePreparationForEveryLiquid) {
  const SwccResult& a = run_cached(0, MeniscusMode::all_admissible, kDrying);
  const SwccResult& b = run_cached(60, MeniscusMode::contacts_only, kWetting);
  EXPECT_EQ(a.preparation.porosity, b.preparation.porosity) << "dry preparation: the liquid does not change it";
  EXPECT_EQ(a.preparation.steps, b.preparation.steps);
}

TEST(Swcc, TableProviderIsAskedOnceForThePathsSuctions) {
  int calls = 0;
  tables::TableSpec asked;
  SwccSpec s = small_spec(20, MeniscusMode::contacts_only, {8e3, 3e3, 8e3});
  s.preparation.sample.particles = 120;
  s.fluid.table_provider = [&](const tables::TableSpec& ts) {
    ++calls;
    asked = ts;
    tables::InputError err;
    auto t = tables::BridgeTable::build(ts, 1, {}, &err);
    if (!t) throw std::runtime_error(err.message);
    return std::make_shared<const tables::BridgeTable>(std::move(*t));
  };
  NullObserver obs;
  const SwccResult r = run_swcc(s, obs);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(asked.suctions_pa, (std::vector<double>{3e3, 8e3}));  // sorted, de-duplicated
  EXPECT_EQ(asked.theta_deg, 20);
  ASSERT_EQ(r.records.size(), 3u);
  // Back at the same suction on the same sample: the same water, to the servo's noise.
  EXPECT_NEAR(r.records[2].saturation, r.records[0].saturation, 0.1 * r.records[0].saturation);
}

TEST(Swcc, ProviderFailureIsReported) {
  SwccSpec s = small_spec(0, MeniscusMode::contacts_only, {5e3});
  s.preparation.sample.particles = 60;
  s.fluid.table_provider = [](const tables::TableSpec&) -> std::shared_ptr<const tables::BridgeTable> {
    return nullptr;
  };
  NullObserver obs;
  EXPECT_THROW(run_swcc(s, obs), std::runtime_error);
}

class CancelInPath final : public Observer {
 public:
  void on_progress(const Progress& p) override {
    if (p.phase.starts_with("suction")) ++suction_calls;
    EXPECT_GE(p.fraction, last_fraction);
    EXPECT_LE(p.fraction, 1.0);
    last_fraction = p.fraction;
  }
  bool cancel_requested() override { return suction_calls > 0; }
  int suction_calls = 0;
  double last_fraction = 0;
};

TEST(Swcc, ObserverCanCancelDuringThePath) {
  SwccSpec s = small_spec(0, MeniscusMode::contacts_only, {20e3, 5e3});
  s.preparation.sample.particles = 120;
  CancelInPath obs;
  const SwccResult r = run_swcc(s, obs);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.records.size(), 2u);
  EXPECT_EQ(obs.suction_calls, 1);
}

std::string rejection(const SwccSpec& s) {
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Swcc, BadSpecsAreRejectedNamingTheField) {
  const SwccSpec good = small_spec(0, MeniscusMode::contacts_only, {1e3, 2e3});
  EXPECT_EQ(rejection(good), "");
  SwccSpec s = good;
  s.suctions_pa.clear();
  EXPECT_NE(rejection(s).find("suctions_pa"), std::string::npos) << rejection(s);
  s = good;
  s.suctions_pa = {1e3, -2e3};
  EXPECT_NE(rejection(s).find("swcc.suctions_pa[1] must be in (0, 1e+08] Pa, got -2000"), std::string::npos) << rejection(s);
  s.suctions_pa = {1e3, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_NE(rejection(s).find("suctions_pa[1]"), std::string::npos) << rejection(s);
  s.suctions_pa = {0.0};
  EXPECT_NE(rejection(s).find("suctions_pa[0]"), std::string::npos) << rejection(s);
  s.suctions_pa = {std::numeric_limits<double>::infinity()};
  EXPECT_NE(rejection(s).find("suctions_pa[0]"), std::string::npos) << rejection(s);
  s.suctions_pa.clear();
  for (int i = 1; i <= 65; ++i) s.suctions_pa.push_back(1e3 * i);
  EXPECT_NE(rejection(s).find("at most 64 distinct"), std::string::npos) << rejection(s);
  s = good;
  s.suctions_pa = {1e3, 50e6};  // u* = u_c R2 / gamma beyond the tables' 2e4 for the largest grains
  EXPECT_NE(rejection(s).find("suctions_pa"), std::string::npos) << rejection(s);
  EXPECT_NE(rejection(s).find("2e4"), std::string::npos) << rejection(s);
  s = good;
  s.fluid.menisci = MeniscusMode::dry;
  EXPECT_NE(rejection(s).find("fluid.menisci"), std::string::npos) << rejection(s);
  s = good;
  s.fluid.enabled = false;
  EXPECT_NE(rejection(s).find("fluid.menisci"), std::string::npos) << rejection(s);
  s = good;
  s.fluid.contact_angle_deg = 95;
  EXPECT_NE(rejection(s).find("contact_angle_deg"), std::string::npos) << rejection(s);
  s = good;
  s.pressure_pa = 0;
  EXPECT_NE(rejection(s).find("swcc.pressure_pa must be in [100, 1e+07] Pa, got 0"), std::string::npos) << rejection(s);
  s = good;
  s.preparation.fluid.enabled = true;
  s.preparation.fluid.suction_pa = 1e3;
  EXPECT_NE(rejection(s).find("preparation.fluid must be disabled"), std::string::npos) << rejection(s);
  s = good;
  s.threads = 0;
  EXPECT_NE(rejection(s).find("threads"), std::string::npos) << rejection(s);
  // run_swcc validates first: nothing runs.
  NullObserver obs;
  s = good;
  s.suctions_pa.clear();
  EXPECT_THROW(run_swcc(s, obs), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::experiments
