// Pendular-regime validity diagnostic: on how many particles do the wetted caps of two menisci
// overlap? The model assumes isolated bridges (Section 1); overlapping caps mean the liquid would
// merge (funicular regime), so a large fraction flags results outside the model's validity.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>


namespace pendular::wet {

// One meniscus between particles i and j: the wetted cap on i is centred on +branch_unit (from
// i's centre toward j), the cap on j on -branch_unit; half-angles delta_i_rad, delta_j_rad.
struct MeniscusCaps {
  std::uint32_t i = 0, j = 0;
  Eigen::Vector3d branch_unit = Eigen::Vector3d::UnitX();  // from i to j; normalised here
  double delta_i_rad = 0, delta_j_rad = 0;
};

// The caps of a meniscus between particles i (radius ri_m) and j (rj_m), l_ij_m from i's centre to
// j's, with the table's filling angles (BridgeValues: delta1 on the SMALLER sphere, delta2 on the
// larger): this maps them onto i or j (equal radii: delta1 on i, the pair's first particle).
inline MeniscusCaps caps_of(std::uint32_t i, std::uint32_t j, double ri_m, double rj_m,
                            const Eigen::Vector3d& l_ij_m, double delta1_rad, double delta2_rad) noexcept {
  const bool i_small = ri_m <= rj_m;
  return MeniscusCaps{i, j, l_ij_m, i_small ? delta1_rad : delta2_rad, i_small ? delta2_rad : delta1_rad};
}

// Fraction of the particle_count particles that carry at least one pair of overlapping caps: two
// caps a, b on one sphere overlap when the angle between their axes is < delta_a + delta_b
// (touching caps, angle == sum, do not count). A meniscus with i == j (a particle bridged to its
// own periodic image) puts both caps on that particle.
// Domain: particle_count > 0, every index < particle_count, branch non-zero, deltas in [0, pi/2];
// throws std::invalid_argument naming the offending meniscus otherwise. Cost: O(sum of degree^2).
// Error: the angle is atan2(|a x b|, a . b), accurate to ~1e-16 rad even for nearly parallel axes.
double overlapping_menisci_fraction(std::size_t particle_count, std::span<const MeniscusCaps> menisci);

}  // namespace pendular::wet
