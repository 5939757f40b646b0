#include "dem/psd.h"

#include <cmath>
#include <stdexcept>

namespace pendular::dem {

ParticleSizeDistribution::ParticleSizeDistribution(std::vector<PsdPoint> curve)
    : curve_(std::move(curve)) {
  if (curve_.size() < 2) throw std::invalid_argument("PSD needs at least two points");
  if (curve_.front().mass_fraction_passing != 0.0 || curve_.back().mass_fraction_passing != 1.0) {
    throw std::invalid_argument("PSD mass fraction must run from 0 to 1");
  }
  for (std::size_t k = 1; k < curve_.size(); ++k) {
    if (!(curve_[k].diameter_m > curve_[k - 1].diameter_m) || curve_[k - 1].diameter_m <= 0.0) {
      throw std::invalid_argument("PSD diameters must be positive and increasing");
    }
    if (curve_[k].mass_fraction_passing < curve_[k - 1].mass_fraction_passing) {
      throw std::invalid_argument("PSD mass fraction must be non-decreasing");
    }
  }
  // Number weight of segment k: integral of (dF/dD) / D^3 over the segment.
  segment_cdf_.assign(curve_.size() - 1, 0.0);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < curve_.size(); ++k) {
    const double a = curve_[k].diameter_m, b = curve_[k + 1].diameter_m;
    const double slope = (curve_[k + 1].mass_fraction_passing - curve_[k].mass_fraction_passing) / (b - a);
    total += slope * 0.5 * (1.0 / (a * a) - 1.0 / (b * b));
    segment_cdf_[k] = total;
  }
  for (double& c : segment_cdf_) c /= total;
}

ParticleSizeDistribution ParticleSizeDistribution::linear_by_mass(double d50_m, double dmax_over_dmin) {
  if (!(d50_m > 0.0) || !(dmax_over_dmin >= 1.0)) {
    throw std::invalid_argument("PSD: D50 must be > 0 and Dmax/Dmin >= 1");
  }
  // Linear by mass: D50 is the midpoint of [Dmin, Dmax].
  const double dmin = 2.0 * d50_m / (1.0 + dmax_over_dmin);
  const double dmax = dmin * dmax_over_dmin;
  if (dmax_over_dmin == 1.0) return ParticleSizeDistribution({{dmin * (1 - 1e-12), 0.0}, {dmin, 1.0}});
  return ParticleSizeDistribution({{dmin, 0.0}, {dmax, 1.0}});
}

std::vector<double> ParticleSizeDistribution::sample_diameters_m(std::size_t n, std::mt19937_64& rng) const {
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = uniform01(rng);
    std::size_t k = 0;
    while (k + 1 < segment_cdf_.size() && u >= segment_cdf_[k]) ++k;
    const double a = curve_[k].diameter_m, b = curve_[k + 1].diameter_m;
    // Inverse CDF of a D^-3 density on [a, b].
    const double v = uniform01(rng);
    const double ia2 = 1.0 / (a * a), ib2 = 1.0 / (b * b);
    d[i] = 1.0 / std::sqrt(ia2 - v * (ia2 - ib2));
  }
  return d;
}

double ParticleSizeDistribution::diameter_at_mass_fraction(double f) const {
  for (std::size_t k = 0; k + 1 < curve_.size(); ++k) {
    const double f0 = curve_[k].mass_fraction_passing, f1 = curve_[k + 1].mass_fraction_passing;
    if (f <= f1 && f1 > f0) {
      const double t = (f - f0) / (f1 - f0);
      return curve_[k].diameter_m + t * (curve_[k + 1].diameter_m - curve_[k].diameter_m);
    }
  }
  return curve_.back().diameter_m;
}

}  // namespace pendular::dem
