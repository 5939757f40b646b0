// Apparent strength from the peaks of triaxial compressions (paper Section 3.3): the Mohr–Coulomb
// criterion sigma1 = Kp sigma3 + 2 c sqrt(Kp), Kp = (1 + sin phi) / (1 - sin phi), fitted by least
// squares over (sigma3, sigma1) peak pairs; and the cohesion at a given friction angle (the paper's
// reading of wet samples: phi is the dry one, the liquid adds cohesion).
//
// What cannot be estimated is nullopt, never 0: a fit needs two distinct sigma3; a standard error
// (and the residual) needs more peaks than the line's two parameters, since two peaks fix the line
// exactly and say nothing about its scatter. Printers show nullopt as n/a (JSON null).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pendular::experiments {

// One peak state at constant lateral stress: sigma1 = sigma3 + q_peak. Pa.
struct Peak {
  double sigma3_pa = 0;
  double sigma1_pa = 0;
};

struct MohrCoulombFit {
  std::optional<double> cohesion_pa, friction_deg;
  // Standard errors from the least-squares covariance (delta method through c = b / (2 sqrt Kp)
  // and phi = asin((Kp - 1) / (Kp + 1))); need three or more peaks.
  std::optional<double> cohesion_stderr_pa, friction_stderr_deg;
  // RMS of sigma1 about the fitted line; needs three or more peaks.
  std::optional<double> residual_pa;
  std::size_t peaks = 0;
  std::size_t distinct_sigma3 = 0;
  std::string why;  // without a fit: why not, in words ("one sigma3", "Kp <= 1: no friction")

  bool ok() const { return friction_deg.has_value(); }
};

// Least squares of sigma1 on sigma3. Non-finite peaks are not used (counted in `peaks` all the same).
MohrCoulombFit fit_mohr_coulomb(const std::vector<Peak>& peaks);

// The friction angle of a cohesionless fit, sigma1 = Kp sigma3 through the origin (least squares:
// Kp = sum sigma3 sigma1 / sum sigma3^2): a dry sample's angle when its c is taken as 0, as the
// calibration (docs/calibration.md) reads it. One peak suffices. Domain: finite peaks with sigma3 > 0
// (others are not used); nullopt without one, or when Kp <= 1 (no friction).
std::optional<double> cohesionless_friction_deg(const std::vector<Peak>& peaks);

// The cohesion of each peak at a given friction angle, c_i = (sigma1 - Kp sigma3) / (2 sqrt Kp):
// their mean and its standard error (two or more peaks). Domain: friction_deg in (0, 90) and at
// least one finite peak; else both nullopt.
struct CohesionEstimate {
  std::optional<double> mean_pa, stderr_pa;
  std::size_t peaks = 0;
};
CohesionEstimate cohesion_at_friction(const std::vector<Peak>& peaks, double friction_deg);

// The cohesion a liquid adds at the dry friction angle: cohesion_at_friction(wet, dry phi) minus the
// dry fit's c. Its standard error is that of the wet peaks' mean. nullopt without a dry fit.
// `wet_is_dry`: the peaks are the dry fit's own (the dry row): exactly 0 (the fitted line passes
// through their mean), with the dry c's standard error (nullopt for an exact two-peak fit: their
// scatter about the line they define says nothing).
CohesionEstimate added_cohesion_at_dry_friction(const std::vector<Peak>& wet, const MohrCoulombFit& dry,
                                                bool wet_is_dry = false);

}  // namespace pendular::experiments
