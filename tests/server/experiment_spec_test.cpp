// Experiment specs at the service boundary: defaults, explicit zeros,
// field-naming validation, and the Mohr–Coulomb fit of campaign peaks.
#include "experiment_service.h"
#include "experiment_spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace {

using pendular::server::ExperimentLimits;
using pendular::server::validate;
using pendular::server::with_defaults;
namespace v1 = pendular::v1;

v1::ExperimentSpec triaxial() {
  v1::ExperimentSpec s;
  s.mutable_triaxial();
  return s;
}

TEST(ExperimentSpec, DefaultsFollowTheIssueAndTable1) {
  auto s = with_defaults(triaxial());
  EXPECT_EQ(s.scene().particles(), 2000);
  EXPECT_DOUBLE_EQ(s.scene().material().young_pa(), 50e6);
  EXPECT_DOUBLE_EQ(s.scene().material().stiffness_ratio(), 0.5);
  EXPECT_DOUBLE_EQ(s.scene().material().friction_deg(), 30);
  EXPECT_DOUBLE_EQ(s.triaxial().confining_pa(), 20e3);
  EXPECT_DOUBLE_EQ(s.triaxial().max_axial_strain(), 0.2);
  EXPECT_DOUBLE_EQ(s.triaxial().inertial_number(), 1e-3);
  EXPECT_EQ(s.fluid().menisci(), "dry");
  EXPECT_EQ(s.triaxial().wetting(), "before_loading");
  EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value());
}

TEST(ExperimentSpec, WettingBeforeLoadingGivesADryPreparation) {
  auto in = triaxial();
  in.mutable_fluid()->set_menisci("contacts_then_stretched");
  in.mutable_fluid()->set_suction_pa(20e3);
  auto s = with_defaults(in);
  s.mutable_triaxial()->set_wetting("during_compaction");
  auto t = pendular::server::to_triaxial(s);
  EXPECT_EQ(t.wetting, pendular::experiments::Wetting::during_compaction);
  EXPECT_TRUE(t.preparation.fluid.enabled);
  s.mutable_triaxial()->set_wetting("before_loading");
  ASSERT_FALSE(validate(s, ExperimentLimits{}).has_value());
  t = pendular::server::to_triaxial(s);
  EXPECT_EQ(t.wetting, pendular::experiments::Wetting::before_loading);
  EXPECT_TRUE(t.fluid.enabled);
  EXPECT_FALSE(t.preparation.fluid.enabled);
  EXPECT_NO_THROW(pendular::experiments::validate(t));
  s.mutable_triaxial()->set_wetting("later");
  const auto e = validate(s, ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "triaxial.wetting");
  EXPECT_NE(e->message.find("before_loading"), std::string::npos) << e->message;
}

TEST(ExperimentSpec, ExplicitZeroFrictionAndDampingAreKept) {
  auto in = triaxial();
  in.mutable_preparation()->set_compaction_friction_deg(0);
  in.mutable_scene()->mutable_material()->set_friction_deg(0);
  in.mutable_scene()->mutable_material()->set_local_damping(0);
  auto s = with_defaults(in);
  EXPECT_EQ(s.preparation().compaction_friction_deg(), 0);
  EXPECT_EQ(s.scene().material().friction_deg(), 0);
  EXPECT_EQ(s.scene().material().local_damping(), 0);
  EXPECT_EQ(pendular::server::to_triaxial(s).preparation.compaction_friction_deg, 0);
}

TEST(ExperimentSpec, ValidationNamesTheFieldAndItsRange) {
  struct Case {
    std::function<void(v1::ExperimentSpec&)> edit;
    std::string field;
    bool resource;
  } cases[] = {
      {[](auto& s) { s.mutable_scene()->set_particles(10); }, "scene.particles", false},
      {[](auto& s) { s.mutable_scene()->set_particles(30000); }, "scene.particles", true},
      {[](auto& s) { s.mutable_triaxial()->set_max_axial_strain(std::nan("")); }, "triaxial.max_axial_strain", false},
      {[](auto& s) { s.mutable_triaxial()->set_confining_pa(-1); }, "triaxial.confining_pa", false},
      {[](auto& s) { s.mutable_scene()->mutable_material()->set_friction_deg(95); }, "scene.material.friction_deg", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("contacts_only"); }, "fluid.suction_pa", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("soggy"); }, "fluid.menisci", false},
      {[](auto& s) { s.mutable_outputs()->set_record_strain_interval(1e-6); }, "outputs.record_strain_interval", false},
      {[](auto& s) { s.mutable_outputs()->set_record_strain_interval(1e-4); }, "outputs.record_strain_interval", true},
      {[](auto& s) { s.mutable_scene()->mutable_psd()->add_curve()->set_diameter_m(1e-4); }, "scene.psd.curve", false},
      {[](auto& s) { s.clear_triaxial(); }, "protocol", false},
  };
  ExperimentLimits limits;
  limits.max_series_rows = 1000;  // 0.2 strain at 1e-4 per record is 2000 rows
  for (const auto& k : cases) {
    auto s = with_defaults(triaxial());
    k.edit(s);
    auto e = validate(s, limits);
    ASSERT_TRUE(e.has_value()) << k.field;
    EXPECT_EQ(e->field.rfind(k.field, 0), 0u) << e->field;
    EXPECT_NE(e->message.find(k.field), std::string::npos) << e->message;
    EXPECT_EQ(e->resource, k.resource) << k.field;
  }
}

v1::ExperimentSpec swcc(std::vector<double> suctions = {1e3, 5e3, 20e3}) {
  v1::ExperimentSpec s;
  s.mutable_fluid()->set_menisci("all_admissible");
  s.mutable_fluid()->set_theta_deg(20);
  for (double u : suctions) s.mutable_swcc()->add_suctions_pa(u);
  return s;
}

TEST(ExperimentSpec, SwccValidationNamesTheFieldAndItsRange) {
  struct Case {
    std::function<void(v1::ExperimentSpec&)> edit;
    std::string field;
    std::string range;
    bool resource;
  } cases[] = {
      {[](auto& s) { s.mutable_swcc()->clear_suctions_pa(); }, "swcc.suctions_pa", "1 to 64", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(1, -2e3); }, "swcc.suctions_pa[1]", "(0, 1e+08] Pa", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(2, std::nan("")); }, "swcc.suctions_pa[2]", "(0, 1e+08] Pa",
       false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(0, 0); }, "swcc.suctions_pa[0]", "(0, 1e+08] Pa", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(0, 2e8); }, "swcc.suctions_pa[0]", "(0, 1e+08] Pa", false},
      {[](auto& s) {
         for (int i = 0; i < 70; ++i) s.mutable_swcc()->add_suctions_pa(1e3 * (i + 30));
       },
       "swcc.suctions_pa", "at most 64 distinct", false},
      {[](auto& s) {
         for (int i = 0; i < 2000; ++i) s.mutable_swcc()->add_suctions_pa(1e3);
       },
       "swcc.suctions_pa", "result limit", true},
      {[](auto& s) { s.mutable_swcc()->set_pressure_pa(50); }, "swcc.pressure_pa", "[100, 1e+07] Pa", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("dry"); }, "fluid.menisci", "contacts_only", false},
      {[](auto& s) { s.mutable_fluid()->set_theta_deg(95); }, "fluid.theta_deg", "[0, 90", false},
  };
  ExperimentLimits limits;
  limits.max_series_rows = 1000;
  for (const auto& k : cases) {
    auto s = with_defaults(swcc());
    k.edit(s);
    auto e = validate(s, limits);
    ASSERT_TRUE(e.has_value()) << k.field;
    EXPECT_EQ(e->field, k.field) << e->message;
    EXPECT_NE(e->message.find(k.field), std::string::npos) << e->message;
    EXPECT_NE(e->message.find(k.range), std::string::npos) << e->message;
    EXPECT_EQ(e->resource, k.resource) << k.field;
  }
}

TEST(ExperimentSpec, SwccNeedsNoFluidSuctionAndConvertsToADryPreparedPath) {
  auto s = with_defaults(swcc({20e3, 5e3, 5e3, 1e3}));
  EXPECT_DOUBLE_EQ(s.swcc().pressure_pa(), 10e3);  // the issue's p = 10 kPa
  // fluid.suction_pa is not required for a path.
  EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value());
  const auto w = pendular::server::to_swcc(s);
  EXPECT_EQ(w.suctions_pa, (std::vector<double>{20e3, 5e3, 5e3, 1e3}));  // path order kept
  EXPECT_DOUBLE_EQ(w.pressure_pa, 10e3);
  EXPECT_TRUE(w.fluid.enabled);
  EXPECT_EQ(w.fluid.menisci, pendular::wet::MeniscusMode::all_admissible);
  EXPECT_DOUBLE_EQ(w.fluid.contact_angle_deg, 20);
  EXPECT_DOUBLE_EQ(w.fluid.surface_tension_n_per_m, 0.073);
  EXPECT_FALSE(w.preparation.fluid.enabled);
  EXPECT_EQ(w.preparation.sample.particles, 2000u);
  EXPECT_NO_THROW(pendular::experiments::validate(w));  // what run_swcc checks first
}

TEST(MohrCoulomb, FrictionStandardErrorFromTheSlope) {
  // Exact peaks: no error. Scatter: the error is that of the slope Kp carried to phi.
  const double kp = 3.0, b = 2 * 2e3 * std::sqrt(3.0);
  std::vector<std::pair<double, double>> pts;
  for (double s3 : {10e3, 20e3, 30e3}) pts.emplace_back(s3, kp * s3 + b);
  EXPECT_NEAR(pendular::server::fit_mohr_coulomb(pts).friction_stderr_deg, 0.0, 1e-9);
  pts = {{10e3, kp * 10e3 + b + 500}, {20e3, kp * 20e3 + b - 1000}, {30e3, kp * 30e3 + b + 500}};
  const auto fit = pendular::server::fit_mohr_coulomb(pts);
  ASSERT_TRUE(fit.ok);
  // Residuals about the fitted line (slope unchanged by this symmetric scatter): +500, -1000, +500;
  // ss = 1.5e6, se(Kp) = sqrt(1.5e6 / 1 / 2e8), phi = 30 deg, dphi/dKp = 2 / (16 cos 30).
  const double se_kp = std::sqrt(1.5e6 / 2e8);
  EXPECT_NEAR(fit.friction_deg, 30.0, 1e-9);
  EXPECT_NEAR(fit.friction_stderr_deg, se_kp * 2.0 / (16.0 * std::cos(M_PI / 6)) * 180.0 / M_PI, 1e-9);
  pts.pop_back();
  EXPECT_EQ(pendular::server::fit_mohr_coulomb(pts).friction_stderr_deg, 0.0) << "two peaks: no estimate";
}

TEST(MohrCoulomb, CohesionAtAGivenFrictionAngle) {
  // Peaks exactly on sigma1 = Kp sigma3 + 2 c sqrt(Kp) with phi = 30 deg (Kp = 3), c = 2 kPa.
  const double kp = 3.0, c = 2e3;
  std::vector<std::pair<double, double>> pts;
  for (double s3 : {10e3, 20e3, 40e3}) pts.emplace_back(s3, kp * s3 + 2 * c * std::sqrt(kp));
  auto at = pendular::server::cohesion_at_friction(pts, 30.0);
  ASSERT_TRUE(at.ok);
  EXPECT_NEAR(at.mean_pa, c, 1e-6);
  EXPECT_NEAR(at.stderr_pa, 0.0, 1e-6);
  // +-600 Pa of scatter in sigma1 about the line: c_i = c +- 600 / (2 sqrt 3); the standard error
  // of two such values is their half-difference.
  pts = {{10e3, kp * 10e3 + 2 * c * std::sqrt(kp) + 600}, {20e3, kp * 20e3 + 2 * c * std::sqrt(kp) - 600}};
  at = pendular::server::cohesion_at_friction(pts, 30.0);
  EXPECT_NEAR(at.mean_pa, c, 1e-6);
  EXPECT_NEAR(at.stderr_pa, 600 / (2 * std::sqrt(kp)), 1e-6);
  EXPECT_FALSE(pendular::server::cohesion_at_friction({}, 30.0).ok);
  EXPECT_FALSE(pendular::server::cohesion_at_friction(pts, 0.0).ok);
}

TEST(MohrCoulomb, RecoversCohesionAndFrictionFromExactPeaks) {
  const double phi = 30 * M_PI / 180, c = 2000;
  const double kp = (1 + std::sin(phi)) / (1 - std::sin(phi));
  std::vector<std::pair<double, double>> pts;
  for (double s3 : {10e3, 20e3, 40e3}) pts.emplace_back(s3, kp * s3 + 2 * c * std::sqrt(kp));
  auto fit = pendular::server::fit_mohr_coulomb(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.friction_deg, 30, 1e-9);
  EXPECT_NEAR(fit.cohesion_pa, 2000, 1e-6);
  EXPECT_NEAR(fit.residual_pa, 0, 1e-6);
  pts[1].second += 300;  // scatter shows in the residual
  EXPECT_GT(pendular::server::fit_mohr_coulomb(pts).residual_pa, 100);
  EXPECT_FALSE(pendular::server::fit_mohr_coulomb({{10e3, 30e3}, {10e3, 31e3}}).ok) << "one sigma3 fits nothing";
}

}  // namespace
