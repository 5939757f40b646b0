#include "dem/particles.h"

#include <numbers>

namespace pendular::dem {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &inv_mass, &inv_inertia}) {
    v->resize(n, 0.0);
  }
  id.resize(n, 0);
}

void Particles::add(double x_m, double y_m, double z_m, double radius_m, double density_kg_m3) {
  const std::size_t i = size();
  resize(i + 1);
  id[i] = static_cast<std::uint32_t>(i);
  x[i] = x_m;
  y[i] = y_m;
  z[i] = z_m;
  radius[i] = radius_m;
  const double m = density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 1.0 / (0.4 * m * radius_m * radius_m);
}

namespace {
template <class T>
void apply(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &inv_mass, &inv_inertia}) {
    apply(*v, order, tmp);
  }
  std::vector<std::uint32_t> tmp_id;
  apply(id, order, tmp_id);
}

double Particles::total_volume_m3() const {
  double v = 0.0;
  for (double r : radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

}  // namespace pendular::dem
