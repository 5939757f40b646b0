// Spheres in structure-of-arrays storage: the force and integration loops stream each field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pendular::dem {

struct Particles {
  // Persistent identity: index order changes when the neighbour list sorts particles spatially.
  std::vector<std::uint32_t> id;
  std::vector<double> x, y, z;     // centre, m (unwrapped between neighbour rebuilds)
  std::vector<double> vx, vy, vz;  // fluctuating velocity (relative to the cell's affine field), m/s
  std::vector<double> wx, wy, wz;  // angular velocity, rad/s
  std::vector<double> fx, fy, fz;  // net force, N
  std::vector<double> tx, ty, tz;  // net torque, N m
  std::vector<double> radius;      // m
  std::vector<double> inv_mass;    // 1/kg
  std::vector<double> inv_inertia; // 1/(kg m^2)

  std::size_t size() const { return radius.size(); }
  void resize(std::size_t n);
  // Appends a sphere at rest; mass and inertia from density.
  void add(double x_m, double y_m, double z_m, double radius_m, double density_kg_m3);
  // Reorders every per-particle array: new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
  double total_volume_m3() const;
};

}  // namespace pendular::dem
