#include "experiments/stress_servo.h"

#include <algorithm>
#include <cmath>

#include "dem/measurements.h"

namespace pendular::experiments {

void StressServo::update(dem::Scene& scene) {
  const Eigen::Matrix3d sigma = dem::total_stress_pa(scene);
  const double volume = scene.cell().volume_m3();
  const double dt = scene.timestep_s();
  const double rmax = settings_.max_strain_rate_per_s;
  Eigen::Matrix3d l = scene.cell().velocity_gradient();
  for (int k = 0; k < 3; ++k) {
    if (!active_[k]) continue;
    const double err = sigma(k, k) - target_[k];  // > 0: too compressed, extend
    const double stiffness = scene.last_measure().affine_stiffness_n_m[k] / volume;  // Pa per unit strain
    double rate_p;
    if (stiffness > 0.0) {
      rate_p = settings_.gain * err / (stiffness * dt);
    } else {
      rate_p = err > 0 ? rmax : -rmax;  // no contacts yet: move at the limit
    }
    rate_p = std::clamp(rate_p, -rmax, rmax);
    // Anti-windup: learn only while the proportional part is in range and contacts exist.
    if (stiffness > 0.0 && std::abs(rate_p) < rmax) {
      integral_rate_[k] = std::clamp(integral_rate_[k] + settings_.integral_gain * rate_p, -rmax, rmax);
    }
    l(k, k) = std::clamp(rate_p + integral_rate_[k], -rmax, rmax);
  }
  scene.cell().set_velocity_gradient(l);
}

}  // namespace pendular::experiments
