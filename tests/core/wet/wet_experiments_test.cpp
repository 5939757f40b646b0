// core/experiments with FluidSpec.enabled: the protocol builds the scene bridge table from the
// sample's radii, hands the capillary law to the scene, and the servo reaches the target TOTAL
// stress with a tensile capillary part.
#include <gtest/gtest.h>

#include <stdexcept>

#include "dem/measurements.h"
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
  EXPECT_EQ(r.scene->capillary()->table, r.bridge_table.get());
  EXPECT_EQ(r.scene->capillary()->mode, wet::MeniscusMode::contacts_then_stretched);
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
  t.preparation.fluid = water_20kpa();
  t.preparation.fluid.suction_pa = 10e3;
  EXPECT_THROW(validate(t), std::invalid_argument);
}

}  // namespace
}  // namespace pendular::experiments
