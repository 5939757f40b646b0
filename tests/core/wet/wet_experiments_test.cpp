// core/experiments with FluidSpec.enabled: the protocol builds the scene bridge table from the
// sample's radii, hands the capillary law to the scene, and the servo reaches the target TOTAL
// stress with a tensile capillary part.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "bridge/branch.h"
#include "dem/measurements.h"
#include "dem/psd.h"
#include "experiments/isotropic.h"
#include "experiments/triaxial.h"

namespace pendular::experiments {
namespace {

FluidSpec water_20kpa() {
  FluidSpec f;
  f.enabled = true;
  f.suction_pa = 20e3;
  f.contact_angle_deg = 20;
  f.surface_tension_n_per_m = 0.073;
  return f;
}

TEST(WetExperiments, IsotropicCompactionWithMenisciReachesTotalStress) {
  IsotropicSpec s;
  s.sample.particles = 400;
  s.sample.seed = 3;
  s.pressure_pa = 10e3;
  s.threads = 1;
  s.fluid = water_20kpa();
  NullObserver obs;
  const IsotropicResult r = run_isotropic(s, obs);
  ASSERT_NE(r.bridge_table, nullptr);
  ASSERT_NE(r.scene, nullptr);
  ASSERT_NE(r.scene->capillary(), nullptr);
  EXPECT_EQ(r.scene->capillary()->table.get(), r.bridge_table.get());
  EXPECT_EQ(r.scene->capillary()->mode, capillary::MeniscusMode::contacts_then_stretched);
  EXPECT_GT(r.scene->settings().neighbor.range_factor, 0.1);  // from the table (~0.14)
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.p_pa, 10e3, 0.01 * 10e3);
  const dem::StepMeasure& m = r.scene->last_measure();
  EXPECT_GT(m.menisci, 0);
  const double v = r.scene->cell().volume_m3();
  const double p_cap = dem::mean_stress_pa(m.stress.stress_pa(dem::ForceType::kCapillary, v));
  const double p_con = dem::mean_stress_pa(m.stress.stress_pa(dem::ForceType::kContact, v));
  EXPECT_LT(p_cap, 0.0);  // capillary forces pull: tensile
  EXPECT_NEAR(p_con + p_cap, r.p_pa, 1e-9 * r.p_pa);
}

TEST(WetExperiments, WetSummaryAtTheEndOfCompaction) {
  IsotropicSpec s;
  s.sample.particles = 300;
  s.sample.seed = 5;
  s.pressure_pa = 10e3;
  s.fluid = water_20kpa();
  NullObserver obs;
  const IsotropicResult wet20 = run_isotropic(s, obs);
  ASSERT_TRUE(wet20.converged);
  const WetSummary& w = wet20.wet;
  ASSERT_TRUE(w.wet);
  EXPECT_EQ(static_cast<std::int64_t>(w.menisci), wet20.scene->last_measure().menisci);
  EXPECT_GT(w.saturation, 0.0);
  EXPECT_LT(w.saturation, 0.2) << "pendular regime: a few percent at 20 kPa";
  EXPECT_LT(w.p_cap_pa, 0.0);
  EXPECT_NEAR(w.p_chi_pa + w.p_gamma_pa, w.p_cap_pa, 1e-9 * std::abs(w.p_cap_pa));  // Eq. 18
  // The capillary stress measured at the record step is the one the servo balanced.
  const double v = wet20.scene->cell().volume_m3();
  const double p_cap_step =
      dem::mean_stress_pa(wet20.scene->last_measure().stress.stress_pa(dem::ForceType::kCapillary, v));
  EXPECT_NEAR(w.p_cap_forces_pa, p_cap_step, 1e-3 * std::abs(p_cap_step));
  EXPECT_GE(w.overlapping_menisci_fraction, 0.0);
  EXPECT_LE(w.overlapping_menisci_fraction, 1.0);
  // A larger contact angle holds less water at the same suction (the paper's Table 2 trend).
  s.fluid.contact_angle_deg = 60;
  const IsotropicResult wet60 = run_isotropic(s, obs);
  ASSERT_TRUE(wet60.converged);
  EXPECT_LT(wet60.wet.saturation, wet20.wet.saturation);
  EXPECT_GT(wet60.wet.p_cap_pa, wet20.wet.p_cap_pa) << "and a weaker (less tensile) capillary stress";
  // A dry run reports no wet state.
  s.fluid = FluidSpec{};
  EXPECT_FALSE(run_isotropic(s, obs).wet.wet);
}

// A short wet triaxial records, at every record, the contact stress apart from the total and the
// wet state: total = contact + force-based capillary (averaged alike, so to averaging noise), Eq. 18
// holds per record, and, the liquid pulling the grains together, the contact mean stress exceeds
// the total one.
TEST(WetExperiments, TriaxialRecordsContactAndCapillaryStresses) {
  TriaxialSpec t;
  t.preparation.sample.particles = 300;
  t.preparation.sample.seed = 7;
  t.fluid = water_20kpa();
  t.confining_pa = 10e3;
  t.max_axial_strain = 0.01;
  t.record_strain_interval = 0.001;
  NullObserver obs;
  const TriaxialResult r = run_triaxial(t, obs);
  ASSERT_TRUE(r.completed);
  ASSERT_GE(r.records.size(), 10u);
  for (const TriaxialRecord& rec : r.records) {
    EXPECT_GT(rec.menisci, 0u);
    EXPECT_GT(rec.saturation, 0.0);
    EXPECT_LT(rec.p_cap_pa, 0.0);
    EXPECT_NEAR(rec.p_chi_pa + rec.p_gamma_pa, rec.p_cap_pa, 1e-9 * std::abs(rec.p_cap_pa));
    EXPECT_GT(rec.p_cont_pa, rec.p_pa) << "menisci pull the grains together: contacts carry more";
    // The force-based capillary stress is taken at the record step, the others are averages over
    // the steps since the previous record: they agree to a few percent of the capillary part.
    EXPECT_NEAR(rec.p_cont_pa + rec.p_cap_forces_pa, rec.p_pa, 0.05 * std::abs(rec.p_cap_forces_pa))
        << "at strain " << rec.axial_strain;
  }
  EXPECT_GT(r.summary.eta_cont_peak, 0.0);
  EXPECT_GT(r.summary.p_cont_at_peak_pa, 0.0);
}

// Wetting::before_loading: the preparation is the dry test's own (same seed: the same compacted
// and stabilised sample, bit for bit), then menisci form at its contacts and the servo brings the
// total stress back to sigma3 before loading: the capillary pull contracts the sample a little.
TEST(WetExperiments, WettingBeforeLoadingSharesTheDrySample) {
  TriaxialSpec dry;
  dry.preparation.sample.particles = 300;
  dry.preparation.sample.seed = 7;
  dry.preparation.preset = Preparation::dense;
  dry.confining_pa = 10e3;
  dry.max_axial_strain = 0.005;
  TriaxialSpec wet = dry;
  wet.fluid = water_20kpa();
  wet.wetting = Wetting::before_loading;
  NullObserver obs;
  const TriaxialResult d = run_triaxial(dry, obs), w = run_triaxial(wet, obs);
  ASSERT_TRUE(d.completed);
  ASSERT_TRUE(w.completed);
  EXPECT_EQ(w.preparation.steps, d.preparation.steps);
  EXPECT_EQ(w.preparation.porosity, d.preparation.porosity);  // the same compacted sample
  EXPECT_FALSE(w.preparation.wet.wet);                        // compacted dry
  EXPECT_GT(w.stabilisation_steps, d.stabilisation_steps);    // plus the wetting hold
  ASSERT_TRUE(w.wet_initial.wet);
  EXPECT_GT(w.wet_initial.menisci, 0u);
  EXPECT_GT(w.wet_initial.saturation, 0.0);
  EXPECT_LT(w.wet_initial.p_cap_pa, 0.0);
  EXPECT_LT(w.porosity_initial, d.porosity_initial);          // the liquid's pull contracts it
  EXPECT_GT(w.porosity_initial, d.porosity_initial - 0.01);   // a little
  for (const TriaxialRecord& rec : w.records) EXPECT_GT(rec.menisci, 0u);
  // Compacting wet instead (the other option) gives another sample.
  wet.wetting = Wetting::during_compaction;
  const TriaxialResult c = run_triaxial(wet, obs);
  EXPECT_TRUE(c.preparation.wet.wet);
  EXPECT_NE(c.preparation.porosity, d.preparation.porosity);
}

// Issue 13's done-when: a wet isotropic run on a grading with Dmax/Dmin = 10 completes and reports
// how many pairs had no admissible bridge. At 1 kPa (u* from 0.07 to 0.7) and theta = 20 deg the
// contact bridge of a pair of radius ratio beyond about 5 would need delta1 > 90 - theta: those
// contacts hold no meniscus and are counted, and the count is the solver's (bridge::contact has
// no stable bridge for them), up to the few pairs in the table's boundary band.
TEST(WetExperiments, WideGradingReportsPairsWithoutAdmissibleBridge) {
  IsotropicSpec s;
  s.sample.particles = 400;
  s.sample.seed = 2;
  s.sample.psd_curve = dem::ParticleSizeDistribution::linear_by_mass(0.058e-3, 10.0).curve();
  s.pressure_pa = 10e3;
  s.fluid = water_20kpa();
  s.fluid.suction_pa = 1e3;
  s.fluid.menisci = capillary::MeniscusMode::contacts_only;
  NullObserver obs;
  const IsotropicResult r = run_isotropic(s, obs);
  ASSERT_TRUE(r.converged);
  ASSERT_NE(r.bridge_table, nullptr);
  // The table spans the sampled radii: up to the curve's 10 (400 draws reach about 9).
  EXPECT_GT(r.bridge_table->r_max(), 7.0);
  EXPECT_LE(r.bridge_table->r_max(), 10.0 + 1e-9);
  const WetSummary& w = r.wet;
  ASSERT_TRUE(w.wet);
  EXPECT_GT(w.menisci, 0u);
  EXPECT_GT(w.pairs_without_bridge, 0u);
  // Every contact either holds a meniscus or is counted: contacts_only has one at every contact
  // with an admissible bridge. And the counted ones are those the solver has no bridge for.
  const dem::Scene& sc = *r.scene;
  const dem::Particles& P = sc.particles();
  const dem::PairList& pl = sc.pair_list();
  std::size_t contacts = 0, without = 0;
  for (std::size_t q = 0; q < pl.pairs.size(); ++q) {
    const dem::Pair& p = pl.pairs[q];
    const auto sh = dem::image_shift(p.image);
    const Eigen::Vector3d l = Eigen::Vector3d(P.x[p.j], P.y[p.j], P.z[p.j]) +
                              sc.cell().h() * Eigen::Vector3d(sh[0], sh[1], sh[2]) -
                              Eigen::Vector3d(P.x[p.i], P.y[p.i], P.z[p.i]);
    const double ri = P.radius[p.i], rj = P.radius[p.j];
    if (!(l.squaredNorm() < (ri + rj) * (ri + rj))) continue;
    ++contacts;
    const double big = std::max(ri, rj), ratio = big / std::min(ri, rj);
    without += bridge::contact(ratio, 20, 1e3 * big / 0.073).status != bridge::Status::ok;
  }
  // (The meniscus states are those of the last force computation, the positions one integration
  // later: a pair or two may have touched or parted since.)
  EXPECT_NEAR(static_cast<double>(w.menisci + w.pairs_without_bridge), static_cast<double>(contacts),
              std::max(2.0, 0.01 * static_cast<double>(contacts)));
  EXPECT_LE(std::abs(static_cast<double>(without) - static_cast<double>(w.pairs_without_bridge)),
            std::max(2.0, 0.01 * static_cast<double>(without)));
}

TEST(WetExperiments, WettingNamesRoundTrip) {
  EXPECT_EQ(TriaxialSpec{}.wetting, Wetting::before_loading);  // the default
  for (Wetting w : {Wetting::during_compaction, Wetting::before_loading})
    EXPECT_EQ(parse_wetting(to_string(w)), w);
  EXPECT_FALSE(parse_wetting("after"));
  EXPECT_FALSE(parse_wetting(""));
}

TEST(WetExperiments, EnabledFluidIsValidated) {
  FluidSpec f = water_20kpa();
  EXPECT_NO_THROW(validate(f));
  f.suction_pa = 0;
  EXPECT_THROW(validate(f), std::invalid_argument);
  f = water_20kpa();
  f.contact_angle_deg = 95;
  EXPECT_THROW(validate(f), std::invalid_argument);
  TriaxialSpec t;
  t.fluid = water_20kpa();
  EXPECT_NO_THROW(validate(t));
  t.wetting = Wetting::during_compaction;
  t.preparation.fluid = water_20kpa();
  t.preparation.fluid.suction_pa = 10e3;
  EXPECT_THROW(validate(t), std::invalid_argument);
  t.preparation.fluid = water_20kpa();  // equal: fine when compacted wet
  t.wetting = Wetting::during_compaction;
  EXPECT_NO_THROW(validate(t));
  t.wetting = Wetting::before_loading;  // but before_loading needs a dry preparation
  EXPECT_THROW(validate(t), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::experiments
