// Fully periodic, homogeneously deformable cell (as Yade's periodic cell): a cell matrix whose
// columns are the three edge vectors, deformed by a prescribed velocity gradient L (dh/dt = L h).
// Particle velocities are stored as fluctuations about the affine field L x, so the affine part of a
// contact's relative velocity is L times its branch vector.
#pragma once

#include <Eigen/Dense>

namespace pendular::dem {

class PeriodicCell {
 public:
  PeriodicCell() : PeriodicCell(Eigen::Matrix3d::Identity()) {}
  explicit PeriodicCell(const Eigen::Matrix3d& h_m);
  static PeriodicCell box(double lx_m, double ly_m, double lz_m);

  const Eigen::Matrix3d& h() const { return h_; }
  const Eigen::Matrix3d& h_inverse() const { return h_inv_; }
  const Eigen::Matrix3d& velocity_gradient() const { return l_; }
  void set_velocity_gradient(const Eigen::Matrix3d& l_per_s) { l_ = l_per_s; }
  void set_h(const Eigen::Matrix3d& h_m);

  double volume_m3() const { return h_.determinant(); }
  // Distance between opposite faces, per cell vector: the binning limit for neighbour search.
  Eigen::Vector3d perpendicular_widths_m() const;
  // One explicit step of dh/dt = L h.
  void advance(double dt_s);

 private:
  Eigen::Matrix3d h_;
  Eigen::Matrix3d h_inv_;
  Eigen::Matrix3d l_ = Eigen::Matrix3d::Zero();
};

}  // namespace pendular::dem
