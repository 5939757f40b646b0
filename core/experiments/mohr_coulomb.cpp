#include "experiments/mohr_coulomb.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pendular::experiments {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::vector<Peak> finite(const std::vector<Peak>& peaks) {
  std::vector<Peak> out;
  for (const Peak& p : peaks)
    if (std::isfinite(p.sigma3_pa) && std::isfinite(p.sigma1_pa)) out.push_back(p);
  return out;
}

// sigma3 values that differ by more than 1e-9 relative: a fit needs two.
std::size_t distinct_sigma3(std::vector<Peak> pts) {
  std::sort(pts.begin(), pts.end(), [](const Peak& a, const Peak& b) { return a.sigma3_pa < b.sigma3_pa; });
  std::size_t n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (i == 0 || pts[i].sigma3_pa - pts[i - 1].sigma3_pa > 1e-9 * std::abs(pts[i].sigma3_pa)) ++n;
  return n;
}

double kp_of(double friction_deg) {
  const double s = std::sin(friction_deg / kDeg);
  return (1 + s) / (1 - s);
}

// The inverse of kp_of, in radians: sin(phi) = (Kp - 1) / (Kp + 1), for Kp > 1.
double friction_rad_of(double kp) { return std::asin((kp - 1) / (kp + 1)); }

}  // namespace

MohrCoulombFit fit_mohr_coulomb(const std::vector<Peak>& peaks) {
  MohrCoulombFit out;
  out.peaks = peaks.size();
  const std::vector<Peak> pts = finite(peaks);
  out.distinct_sigma3 = distinct_sigma3(pts);
  if (out.distinct_sigma3 < 2) {
    out.why = pts.empty() ? "no peaks" : "one sigma3: a fit needs two";
    return out;
  }
  // Centred sums: the line through the mean, slope Sxy / Sxx.
  const double n = static_cast<double>(pts.size());
  double mx = 0, my = 0;
  for (const Peak& p : pts) {
    mx += p.sigma3_pa;
    my += p.sigma1_pa;
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (const Peak& p : pts) {
    sxx += (p.sigma3_pa - mx) * (p.sigma3_pa - mx);
    sxy += (p.sigma3_pa - mx) * (p.sigma1_pa - my);
  }
  const double kp = sxy / sxx;
  const double b = my - kp * mx;
  if (!(kp > 1)) {
    out.why = "Kp <= 1: sigma1 does not grow faster than sigma3 (no friction)";
    return out;
  }
  const double phi = friction_rad_of(kp);
  const double c = b / (2 * std::sqrt(kp));
  out.friction_deg = phi * kDeg;
  out.cohesion_pa = c;
  if (pts.size() < 3) return out;  // the line is exact: no scatter to estimate errors from
  double ss = 0;
  for (const Peak& p : pts) {
    const double r = p.sigma1_pa - kp * p.sigma3_pa - b;
    ss += r * r;
  }
  out.residual_pa = std::sqrt(ss / n);
  // Covariance of (Kp, b): s^2 [1/Sxx, -mx/Sxx; -mx/Sxx, 1/n + mx^2/Sxx], s^2 = ss / (n - 2).
  const double s2 = ss / (n - 2);
  const double var_k = s2 / sxx, var_b = s2 * (1 / n + mx * mx / sxx), cov_kb = -s2 * mx / sxx;
  const double dphi_dk = 2 / ((kp + 1) * (kp + 1) * std::cos(phi));
  out.friction_stderr_deg = std::sqrt(var_k) * dphi_dk * kDeg;
  const double dc_db = 1 / (2 * std::sqrt(kp)), dc_dk = -c / (2 * kp);
  const double var_c = dc_db * dc_db * var_b + dc_dk * dc_dk * var_k + 2 * dc_db * dc_dk * cov_kb;
  out.cohesion_stderr_pa = std::sqrt(std::max(0.0, var_c));
  return out;
}

std::optional<double> cohesionless_friction_deg(const std::vector<Peak>& peaks) {
  double s31 = 0, s33 = 0;
  for (const Peak& p : finite(peaks)) {
    if (!(p.sigma3_pa > 0)) continue;
    s31 += p.sigma3_pa * p.sigma1_pa;
    s33 += p.sigma3_pa * p.sigma3_pa;
  }
  if (!(s33 > 0)) return std::nullopt;
  const double kp = s31 / s33;
  if (!(kp > 1)) return std::nullopt;
  return friction_rad_of(kp) * kDeg;
}

CohesionEstimate cohesion_at_friction(const std::vector<Peak>& peaks, double friction_deg) {
  CohesionEstimate out;
  const std::vector<Peak> pts = finite(peaks);
  out.peaks = pts.size();
  if (pts.empty() || !(friction_deg > 0 && friction_deg < 90)) return out;
  const double kp = kp_of(friction_deg);
  const double n = static_cast<double>(pts.size());
  double mean = 0;
  for (const Peak& p : pts) mean += (p.sigma1_pa - kp * p.sigma3_pa) / (2 * std::sqrt(kp));
  mean /= n;
  out.mean_pa = mean;
  if (pts.size() < 2) return out;
  double ss = 0;
  for (const Peak& p : pts) {
    const double d = (p.sigma1_pa - kp * p.sigma3_pa) / (2 * std::sqrt(kp)) - mean;
    ss += d * d;
  }
  out.stderr_pa = std::sqrt(ss / (n - 1) / n);
  return out;
}

CohesionEstimate added_cohesion_at_dry_friction(const std::vector<Peak>& wet, const MohrCoulombFit& dry,
                                                bool wet_is_dry) {
  if (!dry.ok()) return {};
  if (wet_is_dry) {
    CohesionEstimate self;
    self.peaks = dry.peaks;
    self.mean_pa = 0.0;
    self.stderr_pa = dry.cohesion_stderr_pa;
    return self;
  }
  CohesionEstimate out = cohesion_at_friction(wet, *dry.friction_deg);
  if (out.mean_pa) *out.mean_pa -= *dry.cohesion_pa;
  return out;
}

}  // namespace pendular::experiments
