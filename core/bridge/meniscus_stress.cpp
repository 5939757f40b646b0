// Closed forms of the Eq. (17) meniscus terms; see meniscus_stress.h for conventions and domains.
#include "bridge/meniscus_stress.h"

#include <cmath>
#include <numbers>

namespace pendular::bridge {
namespace {

constexpr double kPi = std::numbers::pi;

bool finite_positive(double x) noexcept { return std::isfinite(x) && x > 0; }
bool finite_nonnegative(double x) noexcept { return std::isfinite(x) && x >= 0; }

// R int_cap n (x) n dS for a cap of half-angle d on a sphere of radius R. With beta the polar angle
// from the cap's axis, n = (sin b cos phi, sin b sin phi, +-cos b) and dS = R^2 sin b db dphi:
//   zz: 2 pi R^2 int cos^2 b sin b db = 2 pi R^2 (1 - c^3) / 3
//   xx: pi R^2 int sin^3 b db        = pi R^2 (2 - 3c + c^3) / 3
// (the sign of n_z only flips the rho-z entries, which integrate to zero over phi). Written with
// h = 1 - c = 2 sin^2(d/2), because 1 - c and 2 - 3c + c^3 = (1-c)^2 (2+c) cancel for small d.
AxisymmetricTensor cap_nn(double radius, double delta) noexcept {
  const double s = std::sin(0.5 * delta);
  const double h = 2 * s * s;  // 1 - cos(delta)
  const double c = 1 - h;
  const double k = kPi * radius * radius * radius / 3;
  return {k * h * h * (2 + c), 2 * k * h * (1 + c + c * c)};
}

// R int_Gamma e (x) n dl on the contact circle of radius rho = R sin d, length 2 pi rho. In the
// (e_rho, e_z) plane of the small sphere, n = (sin d, cos d) and e = (-cos(d+theta), sin(d+theta));
// the large sphere is the mirror image z -> -z, which flips only the rho-z entries. Averaging
// e_rho (x) e_rho over phi gives (e_x(x)e_x + e_y(x)e_y)/2, and the rho-z entries vanish.
AxisymmetricTensor line_en(double radius, double delta, double theta) noexcept {
  const double sd = std::sin(delta);
  const double k = kPi * radius * radius * sd;  // R * rho * pi
  return {-k * std::cos(delta + theta) * sd, 2 * k * std::sin(delta + theta) * std::cos(delta)};
}

// Projected area / pi of the cap is rho^2; the line force e_z component is 2 pi rho sin(d+theta).
// In units of 2 pi gamma R2: rho sin(d + theta) + u* rho^2 / 2, the l.h.s. of Eq. (6).
double pulling_force_star(double rho, double delta, double theta, double ustar) noexcept {
  return rho * std::sin(delta + theta) + 0.5 * ustar * rho * rho;
}

}  // namespace

Eigen::Matrix3d to_cell_frame(const AxisymmetricTensor& t, const Eigen::Vector3d& branch) noexcept {
  const double len = branch.norm();
  if (!finite_positive(len)) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d u = branch / len;
  return t.transverse * Eigen::Matrix3d::Identity() + (t.axial - t.transverse) * (u * u.transpose());
}

AxisymmetricTensor MeniscusTensors::chi_times_volume() const noexcept {
  return AxisymmetricTensor{vstar, vstar} + cap_nn_small + cap_nn_large;
}

AxisymmetricTensor MeniscusTensors::xi_times_volume() const noexcept {
  return lg_projection + line_small + line_large;
}

MeniscusTensors meniscus_tensors(const BridgeState& b) noexcept {
  MeniscusTensors m;
  if (!b.ok()) return m;
  const double r1 = 1 / b.r;
  m.vstar = b.vstar;
  m.cap_nn_small = cap_nn(r1, b.delta1_rad);
  m.cap_nn_large = cap_nn(1.0, b.delta2_rad);
  m.lg_projection = {b.sstar - b.pi_rr, b.sstar - b.pi_zz};
  m.line_small = line_en(r1, b.delta1_rad, b.theta_rad);
  m.line_large = line_en(1.0, b.delta2_rad, b.theta_rad);
  return m;
}

AxisymmetricTensor meniscus_stress_times_volume_star(const BridgeState& b) noexcept {
  if (!b.ok()) return {};
  const MeniscusTensors m = meniscus_tensors(b);
  return -1.0 * (b.ustar * m.chi_times_volume() + m.xi_times_volume());
}

Eigen::Matrix3d meniscus_stress_times_volume(const BridgeState& b, double r2_m, double suction_pa,
                                             double gamma_n_per_m,
                                             const Eigen::Vector3d& branch_unit) noexcept {
  if (!b.ok() || !finite_positive(r2_m) || !finite_nonnegative(suction_pa) ||
      !finite_nonnegative(gamma_n_per_m))
    return Eigen::Matrix3d::Zero();
  const MeniscusTensors m = meniscus_tensors(b);
  const double l2 = r2_m * r2_m, l3 = l2 * r2_m;
  const AxisymmetricTensor s =
      -1.0 * ((suction_pa * l3) * m.chi_times_volume() + (gamma_n_per_m * l2) * m.xi_times_volume());
  return to_cell_frame(s, branch_unit);
}

double p_chi_times_volume(const BridgeState& b, double r2_m, double suction_pa) noexcept {
  if (!b.ok() || !finite_positive(r2_m) || !finite_nonnegative(suction_pa)) return 0;
  // R_p S_p with R1 = 1/r: cap_area1 is already in R2^2 units.
  const double star = 3 * b.vstar + b.cap_area1 / b.r + b.cap_area2;
  return -suction_pa * r2_m * r2_m * r2_m * star / 3;
}

double p_gamma_times_volume(const BridgeState& b, double r2_m, double gamma_n_per_m) noexcept {
  if (!b.ok() || !finite_positive(r2_m) || !finite_nonnegative(gamma_n_per_m)) return 0;
  const double lines = 2 * kPi * (b.contact_radius1 / b.r + b.contact_radius2);  // sum R_p Gamma_p
  const double star = 2 * b.sstar + lines * std::sin(b.theta_rad);
  return -gamma_n_per_m * r2_m * r2_m * star / 3;
}

AxisymmetricTensor love_weber_capillary_star(const BridgeState& b) noexcept {
  if (!b.ok()) return {};
  // f_2 = -F u (attraction, force on the large sphere), l_12 = |l| u.
  return {0.0, -2 * kPi * b.fstar * (1 + 1 / b.r + b.dstar)};
}

Eigen::Matrix3d love_weber_capillary_times_volume(const BridgeState& b, double r2_m,
                                                  double gamma_n_per_m,
                                                  const Eigen::Vector3d& branch_unit) noexcept {
  if (!b.ok() || !finite_positive(r2_m) || !finite_nonnegative(gamma_n_per_m))
    return Eigen::Matrix3d::Zero();
  return to_cell_frame((gamma_n_per_m * r2_m * r2_m) * love_weber_capillary_star(b), branch_unit);
}

double axial_force_on_small_sphere(const BridgeState& b) noexcept {
  if (!b.ok()) return 0;
  return pulling_force_star(b.contact_radius1, b.delta1_rad, b.theta_rad, b.ustar);
}

double axial_force_on_large_sphere(const BridgeState& b) noexcept {
  if (!b.ok()) return 0;
  return -pulling_force_star(b.contact_radius2, b.delta2_rad, b.theta_rad, b.ustar);
}

}  // namespace pendular::bridge
