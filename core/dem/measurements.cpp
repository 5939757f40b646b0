#include "dem/measurements.h"

namespace pendular::dem {

double solid_volume_m3(const Particles& p) { return p.total_volume_m3(); }

double porosity(const Scene& s) { return 1.0 - solid_volume_m3(s.particles()) / s.cell().volume_m3(); }

Eigen::Matrix3d stress_pa(const Scene& s, ForceType t) {
  return s.last_measure().stress.stress_pa(t, s.cell().volume_m3());
}

Eigen::Matrix3d total_stress_pa(const Scene& s) {
  return s.last_measure().stress.total_stress_pa(s.cell().volume_m3());
}

double coordination_number(const Scene& s) {
  return 2.0 * static_cast<double>(s.last_measure().contacts) / static_cast<double>(s.particles().size());
}

double unbalanced_force_ratio(const Scene& s) {
  const StepMeasure& m = s.last_measure();
  if (m.contacts == 0 || m.contact_force_sum_n <= 0.0) return 1.0;
  const double mean_net = m.net_force_sum_n / static_cast<double>(s.particles().size());
  const double mean_contact = m.contact_force_sum_n / static_cast<double>(m.contacts);
  return mean_net / mean_contact;
}

double kinetic_energy_j(const Particles& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e += 0.5 / p.inv_mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    e += 0.5 / p.inv_inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return e;
}

Eigen::Matrix3d cell_strain(const PeriodicCell& cell, const Eigen::Matrix3d& h0) {
  const Eigen::Matrix3d f = cell.h() * h0.inverse();
  return 0.5 * (f + f.transpose()) - Eigen::Matrix3d::Identity();
}

}  // namespace pendular::dem
