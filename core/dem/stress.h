// Love-Weber stress (paper Eq. 15), sigma = (1/V) sum f2 (x) l12, accumulated per force type so
// that contact and capillary contributions can be reported apart while servos use the total.
// Sign: compression positive (f2 is the force on particle 2, l12 points from 1 to 2).
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Dense>

namespace pendular::dem {

enum class ForceType : std::size_t { kContact = 0, kCapillary = 1 };
inline constexpr std::size_t kForceTypeCount = 2;

struct StressAccumulator {
  // Sums of f (x) l, N m (not yet divided by the volume).
  std::array<Eigen::Matrix3d, kForceTypeCount> moment_nm{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};

  void clear() {
    for (auto& m : moment_nm) m.setZero();
  }
  void add(ForceType t, const Eigen::Matrix3d& m) { moment_nm[static_cast<std::size_t>(t)] += m; }
  Eigen::Matrix3d stress_pa(ForceType t, double volume_m3) const {
    return moment_nm[static_cast<std::size_t>(t)] / volume_m3;
  }
  Eigen::Matrix3d total_stress_pa(double volume_m3) const {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (const auto& m : moment_nm) s += m;
    return s / volume_m3;
  }
};

inline double mean_stress_pa(const Eigen::Matrix3d& s) { return s.trace() / 3.0; }

}  // namespace pendular::dem
