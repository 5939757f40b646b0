#include "dem/periodic_cell.h"

#include <stdexcept>

namespace pendular::dem {

PeriodicCell::PeriodicCell(const Eigen::Matrix3d& h_m) { set_h(h_m); }

PeriodicCell PeriodicCell::box(double lx_m, double ly_m, double lz_m) {
  return PeriodicCell(Eigen::Vector3d(lx_m, ly_m, lz_m).asDiagonal());
}

void PeriodicCell::set_h(const Eigen::Matrix3d& h_m) {
  if (!(h_m.determinant() > 0.0)) throw std::invalid_argument("cell matrix must have positive volume");
  h_ = h_m;
  h_inv_ = h_.inverse();
}

Eigen::Vector3d PeriodicCell::perpendicular_widths_m() const {
  const double v = volume_m3();
  Eigen::Vector3d w;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = h_.col((k + 1) % 3), b = h_.col((k + 2) % 3);
    w[k] = v / a.cross(b).norm();
  }
  return w;
}

void PeriodicCell::advance(double dt_s) {
  set_h((Eigen::Matrix3d::Identity() + l_ * dt_s) * h_);
}

}  // namespace pendular::dem
