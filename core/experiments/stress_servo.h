// Stress servo on the periodic cell: drives diagonal velocity-gradient components so that the
// TOTAL stress (all force types) meets a target on the chosen axes. The proportional part uses the
// affine stiffness of the current contacts (strain step = gain * error / stiffness, as Yade's
// PeriTriaxController), the integral part learns the steady rate a loading path needs (e.g. the
// lateral expansion during triaxial compression) so no steady error is left.
#pragma once

#include <array>

#include <Eigen/Dense>

#include "dem/scene.h"

namespace pendular::experiments {

struct ServoSettings {
  double gain = 0.3;              // fraction of the affine-predicted correction applied per step
  double integral_gain = 0.003;   // per step, of the proportional rate
  double max_strain_rate_per_s = 100.0;
};

class StressServo {
 public:
  StressServo(std::array<bool, 3> active_axes, Eigen::Vector3d target_pa, ServoSettings settings)
      : active_(active_axes), target_(target_pa), settings_(settings) {}

  // Reads scene.last_measure() (call after a measuring step), writes the diagonal of the cell's
  // velocity gradient for the active axes; other components are left as they are.
  void update(dem::Scene& scene);
  void set_target(const Eigen::Vector3d& target_pa) { target_ = target_pa; }
  void set_max_rate(double r) { settings_.max_strain_rate_per_s = r; }
  const Eigen::Vector3d& target() const { return target_; }

 private:
  std::array<bool, 3> active_;
  Eigen::Vector3d target_;
  ServoSettings settings_;
  Eigen::Vector3d integral_rate_ = Eigen::Vector3d::Zero();
};

}  // namespace pendular::experiments
