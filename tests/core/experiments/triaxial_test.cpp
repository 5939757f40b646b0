// Triaxial compression: servo accuracy and summary arithmetic.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "experiments/triaxial.h"

namespace pendular::experiments {
namespace {

TEST(Triaxial, ServoHoldsConfiningStressWithinOnePercent) {
  TriaxialSpec spec;
  spec.preparation.sample.particles = 400;
  spec.preparation.sample.seed = 5;
  spec.confining_pa = 20e3;
  spec.max_axial_strain = 0.02;
  spec.record_strain_interval = 0.0005;
  spec.threads = 1;
  NullObserver obs;
  const TriaxialResult r = run_triaxial(spec, obs);
  ASSERT_TRUE(r.completed);
  ASSERT_GE(r.records.size(), 30u);
  for (const TriaxialRecord& rec : r.records) {
    EXPECT_NEAR(rec.sigma_lateral_x_pa, 20e3, 0.01 * 20e3) << "at strain " << rec.axial_strain;
    EXPECT_NEAR(rec.sigma_lateral_y_pa, 20e3, 0.01 * 20e3) << "at strain " << rec.axial_strain;
  }
  EXPECT_LT(r.summary.max_lateral_error, 0.01);
  // Dry: the contact stress is the whole stress, and no wet column is filled.
  for (const TriaxialRecord& rec : r.records) {
    EXPECT_NEAR(rec.p_cont_pa, rec.p_pa, 1e-9 * rec.p_pa);
    EXPECT_NEAR(rec.q_cont_pa, rec.q_pa, 1e-9 * rec.p_pa);
    EXPECT_EQ(rec.menisci, 0u);
    EXPECT_EQ(rec.saturation, 0.0);
  }
  EXPECT_GT(r.summary.eta_cont_peak, 0.2);
  EXPECT_NEAR(r.summary.eta_cont_peak, r.summary.q_cont_at_peak_pa / r.summary.p_cont_at_peak_pa, 1e-12);
  // Loading did happen: the axial stress rose well above sigma3 and the strain target was reached.
  EXPECT_GE(r.records.back().axial_strain, 0.02);
  EXPECT_GT(r.summary.peak_q_pa, 0.2 * 20e3);
  // Axial rate from the inertial number: I = rate d50 sqrt(rho / sigma3).
  EXPECT_NEAR(r.axial_strain_rate_per_s * 0.058e-3 * std::sqrt(2650.0 / 20e3), 1e-3, 1e-9);
}

TEST(Triaxial, SummaryPeakResidualAndFrictionAngle) {
  std::vector<TriaxialRecord> recs;
  for (int k = 0; k <= 100; ++k) {
    TriaxialRecord r;
    r.axial_strain = 0.002 * k;
    r.sigma_lateral_x_pa = r.sigma_lateral_y_pa = 20e3;
    // Rise to q = 40 kPa at 5 % then soften to 30 kPa.
    const double q = r.axial_strain <= 0.05 ? 40e3 * r.axial_strain / 0.05
                                            : 30e3 + 10e3 * std::exp(-(r.axial_strain - 0.05) / 0.01);
    r.sigma_axial_pa = 20e3 + q;
    r.q_pa = q;
    r.p_pa = 20e3 + q / 3.0;
    // Contact stresses: the total plus a tension the liquid carries (p_cap = -2 kPa, q_cap = 0), so
    // the contact stress ratio peaks at the same strain but lower than q/p would.
    r.p_cont_pa = r.p_pa + 2e3;
    r.q_cont_pa = r.q_pa;
    recs.push_back(r);
  }
  const TriaxialSummary s = summarise(recs, 20e3, 0.1);
  EXPECT_DOUBLE_EQ(s.peak_q_pa, 40e3);
  EXPECT_NEAR(s.strain_at_peak, 0.05, 1e-12);
  EXPECT_NEAR(s.phi_peak_deg, std::asin(40.0 / 80.0) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(s.residual_q_pa, 30e3, 1.0);
  EXPECT_NEAR(s.phi_residual_deg, std::asin(30.0 / 70.0) * 180.0 / std::numbers::pi, 1e-3);
  EXPECT_DOUBLE_EQ(s.max_lateral_error, 0.0);
  // q/(p + 2 kPa) with p = 20 kPa + q/3 rises with q: its maximum is at the q peak.
  EXPECT_NEAR(s.strain_at_cont_peak, 0.05, 1e-12);
  EXPECT_NEAR(s.p_cont_at_peak_pa, 20e3 + 40e3 / 3.0 + 2e3, 1e-6);
  EXPECT_NEAR(s.q_cont_at_peak_pa, 40e3, 1e-6);
  EXPECT_NEAR(s.eta_cont_peak, 40e3 / (22e3 + 40e3 / 3.0), 1e-12);
}

TEST(Triaxial, RejectsEnabledFluidAndBadStrain) {
  TriaxialSpec spec;
  spec.fluid.enabled = true;
  EXPECT_THROW(validate(spec), std::invalid_argument);
  spec.fluid.enabled = false;
  spec.max_axial_strain = 0.9;
  EXPECT_THROW(validate(spec), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::experiments
