// One meniscus's contribution to the capillary stress tensor, paper Section 4.1, Eqs. (17)-(18).
//
//   sigma_cap = -u_c chi - gamma xi
//   chi V = V_l delta + sum_p R_p int_{S_p^l} n (x) n dS
//   xi  V = int_{S_lg} (delta - n (x) n) dS + sum_p R_p int_{Gamma_p} e (x) n dl
//
// Sign conventions (all checked by tests/core/bridge/test_meniscus_stress.cpp):
//  * Stress is COMPRESSION-POSITIVE, as in the paper (Love-Weber Eq. 15 with f_2 the force on 2
//    and l_12 from 1 to 2 is positive for a repulsive contact). Suction u_c > 0 therefore gives
//    a negative (tensile) sigma_cap.
//  * u_c = u_g - u_l >= 0 (Eq. 1): relative to the gas, the liquid pressure is -u_c.
//  * Meniscus frame (e_rho, e_phi, e_z): e_z along the line of centres from the SMALL sphere
//    (radius R1 = R2/r) to the LARGE sphere (radius R2). Every tensor here is diag(a, a, b).
//  * n on a wetted cap and in the line terms: the outward normal of the solid. The wetted cap of
//    half-angle delta_p is centred on the axis pointing toward the other sphere.
//  * e: unit tangent of the meniscus meridian at the contact line, pointing from the line into
//    the liquid-gas interface (the direction in which surface tension pulls on the solid). Then
//    e . n = sin(theta), which is the sign in Eq. (18); on the small sphere
//    e = -cos(delta1 + theta) e_rho + sin(delta1 + theta) e_z.
//  * The liquid pulls each sphere toward the other one: the e_z force component on the small
//    sphere is +F*, on the large sphere -F* (units 2 pi gamma R2), i.e. Eq. (9) follows from
//    pressure -u_c on the cap plus gamma e along the contact line.
//
// Exact identity (virial theorem for liquid + interface, derived in docs/capillary_stress.md): for
// one bridge in equilibrium, sigma_cap V of Eq. (17) equals the Love-Weber force term
// f_2 (x) l_12 = -F |l| e_z (x) e_z with |l| = R1 + R2 + d. Its transverse component vanishes, by
// cancellation between the pressure and surface-tension terms: over the 53 test bridges it is
// <= 9e-17 x (largest term) with Method::fast and 4e-15 with Method::arclength (rel_tol 1e-13),
// and the axial components agree to 6e-16 relative (test Eq17EqualsForceBasedCapillaryStress...).
// So relative accuracy of the transverse component of the SUM is meaningless; of each term it is not.
//
// Units: the *_star and MeniscusTensors quantities are dimensionless with R2 = 1, R1 = 1/r
// (volume-type terms carry R2^3, area-type terms R2^2; stress x volume / (gamma R2^2)). The
// dimensional functions take SI inputs and return Pa m^3 (= N m).
//
// Domain of every function: a BridgeState with ok() (any solver Method); the geometry is meaningful
// for physical bridges. For a state that is not ok() every function returns zeros (never NaN, never
// throws): callers check ok() first, as for every bridge API.
// Error: the cap and line closed forms have no cancellation (half-angle form 1 - cos d =
// 2 sin^2(d/2)), so each entry is good to a few ulps given delta; the one exception is the line's
// transverse entry ~ cos(delta + theta), which has an ABSOLUTE error ~eps pi R^2 sin(delta) as
// delta + theta -> 90 deg. Measured (tests): caps vs 30-point Gauss-Legendre <= 1e-12 relative,
// lines vs the profile's end tangents <= 1e-10 x pi R rho absolute. V*, S*, pi*, d*, F*, delta2
// carry the solver's error (Method::fast: <= 1e-10 relative documented, ~5e-13 observed).
#pragma once

#include <Eigen/Core>

#include "bridge/state.h"

namespace pendular::bridge {

// diag(transverse, transverse, axial) in the meniscus frame.
struct AxisymmetricTensor {
  double transverse = 0;  // rho-rho = phi-phi
  double axial = 0;       // z-z (along the line of centres)

  double trace() const noexcept { return 2 * transverse + axial; }
  friend AxisymmetricTensor operator+(AxisymmetricTensor x, AxisymmetricTensor y) noexcept {
    return {x.transverse + y.transverse, x.axial + y.axial};
  }
  friend AxisymmetricTensor operator*(double s, AxisymmetricTensor x) noexcept {
    return {s * x.transverse, s * x.axial};
  }
};

// Cell frame: a I + (b - a) u (x) u with u = branch / |branch| (small -> large centre).
// Domain: branch finite and non-zero, else the zero matrix. Error: ~2 eps relative per entry.
Eigen::Matrix3d to_cell_frame(const AxisymmetricTensor& t, const Eigen::Vector3d& branch) noexcept;

// The Eq. (17) ingredients of one meniscus, dimensionless (R2 = 1, R1 = 1/r).
struct MeniscusTensors {
  double vstar = 0;                  // V_l / R2^3
  AxisymmetricTensor cap_nn_small;   // R1 int_{cap 1} n (x) n dS / R2^3
  AxisymmetricTensor cap_nn_large;   // R2 int_{cap 2} n (x) n dS / R2^3
  AxisymmetricTensor lg_projection;  // int_{S_lg} (delta - n (x) n) dS / R2^2 = S* delta - pi*
  AxisymmetricTensor line_small;     // R1 int_{Gamma 1} e (x) n dl / R2^2
  AxisymmetricTensor line_large;     // R2 int_{Gamma 2} e (x) n dl / R2^2

  AxisymmetricTensor chi_times_volume() const noexcept;  // chi V / R2^3
  AxisymmetricTensor xi_times_volume() const noexcept;   // xi V / R2^2
};

// Closed forms, for a cap of half-angle d on a sphere of radius R (c = cos d, 1 - c = 2 sin^2(d/2)):
//   R int n(x)n dS = pi R^3 diag((1-c)^2 (2+c)/3, same, 2 (1-c)(1+c+c^2)/3), trace R * 2 pi R^2 (1-c);
//   R int e(x)n dl = pi R^2 sin d diag(-cos(d+theta) sin d, same, 2 sin(d+theta) cos d), trace
//   R 2 pi R sin d sin(theta).
// Domain/error: see the file comment.
MeniscusTensors meniscus_tensors(const BridgeState& b) noexcept;

// sigma_cap V / (gamma R2^2) = -(u* chi V / R2^3 + xi V / R2^2), meniscus frame, u* = b.ustar.
AxisymmetricTensor meniscus_stress_times_volume_star(const BridgeState& b) noexcept;

// One meniscus's sigma_cap V in the cell frame [Pa m^3], Eq. (17):
//   -u_c R2^3 (chi V)* - gamma R2^2 (xi V)*, rotated onto branch (small -> large centre; normalised
//   here). Domain: r2_m > 0, gamma >= 0, suction_pa >= 0, all finite, branch non-zero; otherwise
//   zero. Eq. (17) describes an equilibrium bridge only if suction_pa = b.ustar gamma / r2_m: the
//   shape in b was solved for that suction (not checked here; the caller owns the units).
Eigen::Matrix3d meniscus_stress_times_volume(const BridgeState& b, double r2_m, double suction_pa,
                                             double gamma_n_per_m,
                                             const Eigen::Vector3d& branch_unit) noexcept;

// Eq. (18) per meniscus, times V [Pa m^3]: the trace / 3 of the two parts, from the state's scalar
// fields only (V*, cap areas, S*, contact radii), independently of meniscus_tensors().
//   p_chi V   = -(u_c / 3) (3 V_l + R1 S_1 + R2 S_2)
//   p_gamma V = -(gamma / 3) (2 S_lg + (R1 Gamma_1 + R2 Gamma_2) sin theta), Gamma_p = 2 pi R_p sin d_p
// Domain as meniscus_stress_times_volume (without branch).
double p_chi_times_volume(const BridgeState& b, double r2_m, double suction_pa) noexcept;
double p_gamma_times_volume(const BridgeState& b, double r2_m, double gamma_n_per_m) noexcept;

// Force-based ("Love-Weber", Eq. 15 applied to the capillary force) counterpart, for comparison:
//   f_2 (x) l_12 = -F |l| u (x) u, F = 2 pi gamma R2 F*, |l| = R2 (1 + 1/r + d*).
// Dimensionless version: / (gamma R2^2), meniscus frame, = {0, -2 pi F* (1 + 1/r + d*)}.
AxisymmetricTensor love_weber_capillary_star(const BridgeState& b) noexcept;
Eigen::Matrix3d love_weber_capillary_times_volume(const BridgeState& b, double r2_m,
                                                  double gamma_n_per_m,
                                                  const Eigen::Vector3d& branch_unit) noexcept;

// e_z component (e_z: small -> large centre) of the force of the fluids on one sphere, in units of
// 2 pi gamma R2: pressure -u_c (relative to the gas) over the wetted cap, -p n_out integrated, plus
// gamma e along the contact line. Small sphere: rho1 sin(delta1 + theta) + u* rho1^2 / 2 = +F*
// (attraction toward the large sphere); large sphere: -(rho2 sin(delta2 + theta) + u* rho2^2 / 2)
// = -F*. The transverse resultant vanishes by symmetry. Error: ~3 eps relative given the state.
double axial_force_on_small_sphere(const BridgeState& b) noexcept;
double axial_force_on_large_sphere(const BridgeState& b) noexcept;

}  // namespace pendular::bridge
