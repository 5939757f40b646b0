// Mohr–Coulomb fits of peak states: exact recovery, the n/a cases (no fit, no error estimate), the
// standard errors against the least-squares covariance and against the scatter of repeated noisy
// campaigns, and the cohesion at a given friction angle.
#include "experiments/mohr_coulomb.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

namespace {

using pendular::experiments::added_cohesion_at_dry_friction;
using pendular::experiments::cohesion_at_friction;
using pendular::experiments::cohesionless_friction_deg;
using pendular::experiments::fit_mohr_coulomb;
using pendular::experiments::Peak;

double kp_of(double phi_deg) {
  const double s = std::sin(phi_deg * std::numbers::pi / 180);
  return (1 + s) / (1 - s);
}

std::vector<Peak> on_line(double phi_deg, double c, std::vector<double> sigma3) {
  const double kp = kp_of(phi_deg);
  std::vector<Peak> out;
  for (double s3 : sigma3) out.push_back({s3, kp * s3 + 2 * c * std::sqrt(kp)});
  return out;
}

TEST(MohrCoulomb, RecoversCohesionAndFrictionFromExactPeaks) {
  auto fit = fit_mohr_coulomb(on_line(30, 2000, {10e3, 20e3, 40e3}));
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(*fit.friction_deg, 30, 1e-9);
  EXPECT_NEAR(*fit.cohesion_pa, 2000, 1e-6);
  EXPECT_NEAR(*fit.residual_pa, 0, 1e-6);
  EXPECT_NEAR(*fit.friction_stderr_deg, 0, 1e-9);
  EXPECT_NEAR(*fit.cohesion_stderr_pa, 0, 1e-6);
  EXPECT_EQ(fit.distinct_sigma3, 3u);
  auto scattered = on_line(30, 2000, {10e3, 20e3, 40e3});
  scattered[1].sigma1_pa += 300;
  EXPECT_GT(*fit_mohr_coulomb(scattered).residual_pa, 100);
}

// What cannot be estimated is not reported as zero.
TEST(MohrCoulomb, NoFitAndNoErrorAreNotZero) {
  const auto one = fit_mohr_coulomb({{10e3, 30e3}, {10e3, 31e3}});
  EXPECT_FALSE(one.ok());
  EXPECT_FALSE(one.cohesion_pa.has_value());
  EXPECT_FALSE(one.residual_pa.has_value());
  EXPECT_EQ(one.distinct_sigma3, 1u);
  EXPECT_NE(one.why.find("one sigma3"), std::string::npos) << one.why;
  EXPECT_FALSE(fit_mohr_coulomb({}).ok());
  // sigma1 growing no faster than sigma3: Kp <= 1, no friction angle.
  const auto flat = fit_mohr_coulomb({{10e3, 30e3}, {20e3, 35e3}});
  EXPECT_FALSE(flat.ok());
  EXPECT_NE(flat.why.find("Kp"), std::string::npos) << flat.why;
  // Two peaks: the line passes through both, so there is a fit but no error estimate.
  const auto exact = fit_mohr_coulomb(on_line(30, 1000, {10e3, 20e3}));
  ASSERT_TRUE(exact.ok());
  EXPECT_NEAR(*exact.cohesion_pa, 1000, 1e-6);
  EXPECT_FALSE(exact.cohesion_stderr_pa.has_value());
  EXPECT_FALSE(exact.friction_stderr_deg.has_value());
  EXPECT_FALSE(exact.residual_pa.has_value());
  // A NaN peak is left out, not propagated.
  auto with_nan = on_line(30, 1000, {10e3, 20e3, 40e3});
  with_nan.push_back({std::nan(""), 5e4});
  const auto fit = fit_mohr_coulomb(with_nan);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(*fit.cohesion_pa, 1000, 1e-6);
  EXPECT_EQ(fit.peaks, 4u);
}

// The standard errors are the least-squares covariance carried through c(b, Kp) and phi(Kp):
// checked against the normal equations' inverse and a numerical gradient.
TEST(MohrCoulomb, StandardErrorsFromTheLeastSquaresCovariance) {
  std::vector<Peak> pts = on_line(28, 1500, {10e3, 10e3, 20e3, 20e3, 30e3});
  const double noise[] = {400, -250, -600, 350, 100};
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].sigma1_pa += noise[i];
  const auto fit = fit_mohr_coulomb(pts);
  ASSERT_TRUE(fit.ok());
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = pts[i].sigma3_pa;
    x(i, 1) = 1;
    y(i) = pts[i].sigma1_pa;
  }
  const Eigen::Vector2d beta = (x.transpose() * x).ldlt().solve(x.transpose() * y);
  const double s2 = (y - x * beta).squaredNorm() / (n - 2);
  const Eigen::Matrix2d cov = s2 * (x.transpose() * x).inverse();
  auto c_of = [](double kp, double b) { return b / (2 * std::sqrt(kp)); };
  auto phi_of = [](double kp) { return std::asin((kp - 1) / (kp + 1)) * 180 / std::numbers::pi; };
  const double h = 1e-6 * beta(0), hb = 1e-6 * std::abs(beta(1));
  const Eigen::Vector2d gc((c_of(beta(0) + h, beta(1)) - c_of(beta(0) - h, beta(1))) / (2 * h),
                           (c_of(beta(0), beta(1) + hb) - c_of(beta(0), beta(1) - hb)) / (2 * hb));
  const double gphi = (phi_of(beta(0) + h) - phi_of(beta(0) - h)) / (2 * h);
  EXPECT_NEAR(*fit.cohesion_pa, c_of(beta(0), beta(1)), 1e-6 * std::abs(*fit.cohesion_pa));
  EXPECT_NEAR(*fit.cohesion_stderr_pa, std::sqrt(gc.dot(cov * gc)), 1e-5 * *fit.cohesion_stderr_pa);
  EXPECT_NEAR(*fit.friction_stderr_deg, std::sqrt(cov(0, 0)) * std::abs(gphi), 1e-5 * *fit.friction_stderr_deg);
}

// Over many campaigns with independent Gaussian scatter, the spread of the fitted c and phi is what
// the standard errors predict (delta method, small scatter): 4000 campaigns estimate a standard
// deviation to about 1.1 % (1/sqrt(2 * 4000)); 5 % leaves a margin for the linearisation.
TEST(MohrCoulomb, StandardErrorsMatchTheScatterOfRepeatedCampaigns) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 300.0);
  const int campaigns = 4000;
  double sum_c = 0, sum_c2 = 0, sum_p = 0, sum_p2 = 0, var_c_pred = 0, var_p_pred = 0;
  for (int k = 0; k < campaigns; ++k) {
    auto pts = on_line(30, 2000, {10e3, 10e3, 20e3, 20e3, 40e3, 40e3});
    for (auto& p : pts) p.sigma1_pa += noise(rng);
    const auto fit = fit_mohr_coulomb(pts);
    ASSERT_TRUE(fit.ok());
    sum_c += *fit.cohesion_pa;
    sum_c2 += *fit.cohesion_pa * *fit.cohesion_pa;
    sum_p += *fit.friction_deg;
    sum_p2 += *fit.friction_deg * *fit.friction_deg;
    var_c_pred += *fit.cohesion_stderr_pa * *fit.cohesion_stderr_pa;
    var_p_pred += *fit.friction_stderr_deg * *fit.friction_stderr_deg;
  }
  const double m = campaigns;
  const double sd_c = std::sqrt((sum_c2 - sum_c * sum_c / m) / (m - 1));
  const double sd_p = std::sqrt((sum_p2 - sum_p * sum_p / m) / (m - 1));
  EXPECT_NEAR(std::sqrt(var_c_pred / m), sd_c, 0.05 * sd_c);
  EXPECT_NEAR(std::sqrt(var_p_pred / m), sd_p, 0.05 * sd_p);
  EXPECT_NEAR(sum_c / m, 2000, 3 * sd_c / std::sqrt(m) + 5);  // unbiased to first order
}

TEST(MohrCoulomb, CohesionAtAGivenFrictionAngle) {
  const double kp = 3.0, c = 2e3;  // phi = 30 deg
  auto at = cohesion_at_friction(on_line(30, c, {10e3, 20e3, 40e3}), 30.0);
  ASSERT_TRUE(at.mean_pa && at.stderr_pa);
  EXPECT_NEAR(*at.mean_pa, c, 1e-6);
  EXPECT_NEAR(*at.stderr_pa, 0.0, 1e-6);
  // +-600 Pa of scatter in sigma1: c_i = c +- 600 / (2 sqrt 3); the standard error of two such
  // values is their half-difference.
  std::vector<Peak> pts = {{10e3, kp * 10e3 + 2 * c * std::sqrt(kp) + 600}, {20e3, kp * 20e3 + 2 * c * std::sqrt(kp) - 600}};
  at = cohesion_at_friction(pts, 30.0);
  EXPECT_NEAR(*at.mean_pa, c, 1e-6);
  EXPECT_NEAR(*at.stderr_pa, 600 / (2 * std::sqrt(kp)), 1e-6);
  // One peak: a value, no error.
  at = cohesion_at_friction({pts[0]}, 30.0);
  EXPECT_TRUE(at.mean_pa.has_value());
  EXPECT_FALSE(at.stderr_pa.has_value());
  EXPECT_FALSE(cohesion_at_friction({}, 30.0).mean_pa.has_value());
  EXPECT_FALSE(cohesion_at_friction(pts, 0.0).mean_pa.has_value());
}

// The dry peaks add nothing at their own friction angle (the line passes through their mean); wet
// peaks on a line of the same phi and cohesion c add c minus the dry cohesion.
TEST(MohrCoulomb, CohesionAddedAtTheDryFrictionAngle) {
  auto dry_pts = on_line(30, 300, {10e3, 20e3});
  dry_pts[0].sigma1_pa += 200;
  const auto dry = fit_mohr_coulomb(dry_pts);
  ASSERT_TRUE(dry.ok());
  const auto self = added_cohesion_at_dry_friction(dry_pts, dry);
  ASSERT_TRUE(self.mean_pa);
  EXPECT_NEAR(*self.mean_pa, 0.0, 1e-9 * 1e4);
  const auto wet = added_cohesion_at_dry_friction(on_line(*dry.friction_deg, 2300, {10e3, 20e3}), dry);
  EXPECT_NEAR(*wet.mean_pa, 2300 - *dry.cohesion_pa, 1e-6);
  EXPECT_FALSE(added_cohesion_at_dry_friction(dry_pts, fit_mohr_coulomb({})).mean_pa.has_value());
  // The dry row itself: exactly 0, and no error from an exact two-peak fit (its peaks' c_i agree
  // by construction); with three peaks, the dry c's own standard error.
  const auto own = added_cohesion_at_dry_friction(dry_pts, dry, true);
  EXPECT_EQ(*own.mean_pa, 0.0);
  EXPECT_FALSE(own.stderr_pa.has_value());
  dry_pts.push_back({30e3, kp_of(30) * 30e3 + 2 * 300 * std::sqrt(kp_of(30)) - 150});
  const auto dry3 = fit_mohr_coulomb(dry_pts);
  const auto own3 = added_cohesion_at_dry_friction(dry_pts, dry3, true);
  ASSERT_TRUE(own3.stderr_pa.has_value());
  EXPECT_EQ(*own3.stderr_pa, *dry3.cohesion_stderr_pa);
}

// The cohesionless fit recovers phi from peaks on a line through the origin (one peak suffices),
// and, for peaks on a line with c != 0, gives the least-squares Kp through the origin, computed
// here from its definition; no usable peak, or Kp <= 1, is no angle.
TEST(MohrCoulomb, CohesionlessFit) {
  for (double phi : {10.0, 30.1, 45.0}) {
    const auto one = cohesionless_friction_deg(on_line(phi, 0, {20e3}));
    ASSERT_TRUE(one);
    EXPECT_NEAR(*one, phi, 1e-12 * phi);
    const auto two = cohesionless_friction_deg(on_line(phi, 0, {10e3, 20e3}));
    ASSERT_TRUE(two);
    EXPECT_NEAR(*two, phi, 1e-12 * phi);
  }
  // sigma1 = 3 sigma3 + 1000 Pa at 10 and 20 kPa: Kp = (1e4 * 31e3 + 2e4 * 61e3) / (1e8 + 4e8) = 3.064.
  const auto c = cohesionless_friction_deg({{10e3, 31e3}, {20e3, 61e3}});
  ASSERT_TRUE(c);
  const double kp = (1e4 * 31e3 + 2e4 * 61e3) / 5e8;
  EXPECT_NEAR(*c, std::asin((kp - 1) / (kp + 1)) * 180 / std::numbers::pi, 1e-12);
  EXPECT_GT(*c, 30.0);  // above the free fit's phi = asin(1/2) = 30 deg, the c > 0 pulled into Kp
  EXPECT_FALSE(cohesionless_friction_deg({}));
  EXPECT_FALSE(cohesionless_friction_deg({{0.0, 5e3}, {-1e3, 2e3}}));  // no sigma3 > 0
  EXPECT_FALSE(cohesionless_friction_deg({{10e3, 9e3}}));              // Kp < 1
  EXPECT_FALSE(cohesionless_friction_deg({{NAN, 1e3}}));
}

}  // namespace
