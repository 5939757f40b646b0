#include "wet/menisci_overlap.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>  // cross product

namespace pendular::wet {
namespace {

struct Cap {
  Eigen::Vector3d axis;
  double delta;
};

void check(std::size_t n, std::size_t k, const MeniscusCaps& m) {
  const auto fail = [k](const std::string& what) {
    throw std::invalid_argument("overlapping_menisci_fraction: meniscus " + std::to_string(k) + " " + what);
  };
  if (m.i >= n || m.j >= n)
    fail("joins particles " + std::to_string(m.i) + ", " + std::to_string(m.j) + " but particle_count is " +
         std::to_string(n));
  const double len = m.branch_unit.norm();
  if (!(std::isfinite(len) && len > 0)) fail("has a zero or non-finite branch vector");
  const double half_pi = 0.5 * std::numbers::pi;
  if (!(m.delta_i_rad >= 0 && m.delta_i_rad <= half_pi && m.delta_j_rad >= 0 && m.delta_j_rad <= half_pi))
    fail("has a filling angle outside [0, pi/2]");
}

}  // namespace

double overlapping_menisci_fraction(std::size_t particle_count, std::span<const MeniscusCaps> menisci) {
  if (particle_count == 0) throw std::invalid_argument("overlapping_menisci_fraction: particle_count must be > 0");
  // Caps grouped by particle (CSR): two passes, no per-particle allocation.
  std::vector<std::size_t> first(particle_count + 1, 0);
  for (std::size_t k = 0; k < menisci.size(); ++k) {
    check(particle_count, k, menisci[k]);
    ++first[menisci[k].i + 1];
    ++first[menisci[k].j + 1];
  }
  for (std::size_t p = 0; p < particle_count; ++p) first[p + 1] += first[p];
  std::vector<Cap> caps(first.back());
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (const MeniscusCaps& m : menisci) {
    const Eigen::Vector3d u = m.branch_unit.normalized();
    caps[fill[m.i]++] = {u, m.delta_i_rad};
    caps[fill[m.j]++] = {-u, m.delta_j_rad};
  }
  std::size_t flagged = 0;
  for (std::size_t p = 0; p < particle_count; ++p) {
    bool overlap = false;
    for (std::size_t a = first[p]; a < first[p + 1] && !overlap; ++a)
      for (std::size_t b = a + 1; b < first[p + 1] && !overlap; ++b) {
        const double angle = std::atan2(caps[a].axis.cross(caps[b].axis).norm(), caps[a].axis.dot(caps[b].axis));
        overlap = angle < caps[a].delta + caps[b].delta;
      }
    if (overlap) ++flagged;
  }
  return static_cast<double>(flagged) / static_cast<double>(particle_count);
}

}  // namespace pendular::wet
