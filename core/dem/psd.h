// Particle size distribution: a cumulative-by-mass curve, piecewise linear in diameter.
// Table 1 of the paper: Dmax/Dmin = 3, D50 = 0.058 mm, linear between Dmin and Dmax.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace pendular::dem {

struct PsdPoint {
  double diameter_m;
  double mass_fraction_passing;  // cumulative, 0..1, non-decreasing
};

class ParticleSizeDistribution {
 public:
  // Explicit curve; throws std::invalid_argument unless diameters increase and the fractions run
  // non-decreasing from 0 to 1.
  explicit ParticleSizeDistribution(std::vector<PsdPoint> curve);
  // Linear-by-mass between Dmin and Dmax with the given median (by mass) and ratio.
  static ParticleSizeDistribution linear_by_mass(double d50_m, double dmax_over_dmin);
  // Table 1 default: D50 = 0.058 mm, Dmax/Dmin = 3.
  static ParticleSizeDistribution paper_default() { return linear_by_mass(0.058e-3, 3.0); }

  // Diameters drawn by NUMBER so that the sampled mass follows the curve (number density ~ dF/dD / D^3).
  std::vector<double> sample_diameters_m(std::size_t n, std::mt19937_64& rng) const;
  double min_diameter_m() const { return curve_.front().diameter_m; }
  double max_diameter_m() const { return curve_.back().diameter_m; }
  // Diameter at which the mass fraction passing is f (inverse of the curve).
  double diameter_at_mass_fraction(double f) const;
  const std::vector<PsdPoint>& curve() const { return curve_; }

 private:
  std::vector<PsdPoint> curve_;
  std::vector<double> segment_cdf_;  // cumulative NUMBER probability at segment ends
};

// Uniform in [0,1) from the top 53 bits: identical on every standard library, unlike
// std::uniform_real_distribution, so a seed reproduces a sample everywhere.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace pendular::dem
