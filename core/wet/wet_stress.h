// Capillary stresses of the menisci in a cell (paper Section 4, Eqs. 15-18), accumulated at record
// steps: Eq. (17) (fluid pressure, contractile skin and their actions on the solids) and, side by
// side, the customary Love-Weber sum over the capillary forces only.
//
// Conventions (as core/dem/stress.h and bridge/meniscus_stress.h): COMPRESSION-POSITIVE; in the
// force sum f2 is the capillary force on particle 2 and l12 the branch from 1 to 2, so attraction
// gives a negative (tensile) contribution -F |l| u (x) u. q = s_zz - (s_xx + s_yy)/2 (the
// triaxial convention of core/experiments, z the loading axis), eta = |q / p|.
// For one isolated equilibrium bridge both tensors are equal (docs/capillary_stress.md); for an
// assembly they differ by the transverse parts, which is why both are reported.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "bridge/state.h"
#include "tables/bridge_table.h"
#include "capillary/capillary_params.h"

namespace pendular::wet {

// The bridge::BridgeState equivalent of a table lookup, for the bridge/meniscus_stress.h closed
// forms: r, theta_rad, ustar, dstar and the looked-up delta1, delta2, V*, F*, S*, pi_rr, pi_zz, plus
// the contact radii sin(delta)/R and cap areas 2 pi R^2 (1 - cos delta) they imply (R1 = 1/r,
// R2 = 1). status ok iff v.status == bridge (else invalid_input, all zeros).
bridge::BridgeState bridge_state_from_table(const tables::BridgeValues& v, double r, double theta_deg,
                                            double ustar, double dstar);

struct CapillaryStressReport {
  std::size_t menisci = 0;
  double liquid_volume_m3 = 0;                                   // sum V_l
  Eigen::Matrix3d sigma_cap_pa = Eigen::Matrix3d::Zero();         // Eq. (17)
  Eigen::Matrix3d sigma_cap_forces_pa = Eigen::Matrix3d::Zero();  // Love-Weber over capillary forces
  double p_cap_pa = 0, q_cap_pa = 0, eta_cap = 0;                 // of sigma_cap (Eq. 17)
  double p_chi_pa = 0, p_gamma_pa = 0;                            // Eq. (18), p_cap = p_chi + p_gamma
  double p_cap_forces_pa = 0, q_cap_forces_pa = 0, eta_cap_forces = 0;  // of sigma_cap_forces
};

// p = tr/3, q = s_zz - (s_xx + s_yy)/2, eta = |q/p| (0 when p == 0).
double mean_pa(const Eigen::Matrix3d& s) noexcept;
double deviator_pa(const Eigen::Matrix3d& s) noexcept;
double stress_ratio(double p_pa, double q_pa) noexcept;

class WetStress {
 public:
  // Domain: validated params (validate(p) == nullopt) with a table; mode dry accepts nothing.
  explicit WetStress(const capillary::CapillaryParams& p);

  void clear() noexcept;

  // One meniscus between particle 1 (radius r1_m) and particle 2 (r2_m), l12_m the branch from 1's
  // centre to 2's (periodic image applied), v the table's values for the pair at
  // d* = max(|l12| - r1 - r2, 0) / R2. Returns false (nothing added) unless v.status == bridge and
  // the inputs are finite with positive radii and |l12| > 0.
  bool add(double r1_m, double r2_m, const Eigen::Vector3d& l12_m, const tables::BridgeValues& v);
  // Same, looking the pair up in the params' table. Returns the lookup status (bridge: added;
  // no_bridge: nothing to add; out_of_domain: an error the caller reports with pair_domain_error).
  tables::LookupStatus add_pair(double r1_m, double r2_m, const Eigen::Vector3d& l12_m);

  // Sums (not divided by the volume): N m = Pa m^3.
  const Eigen::Matrix3d& eq17_times_volume() const noexcept { return eq17_; }
  const Eigen::Matrix3d& forces_times_volume() const noexcept { return forces_; }
  std::size_t menisci() const noexcept { return count_; }
  double liquid_volume_m3() const noexcept { return liquid_m3_; }

  // Divided by the cell volume. Domain: volume_m3 > 0 and finite, else throws std::invalid_argument.
  CapillaryStressReport report(double volume_m3) const;

 private:
  capillary::CapillaryParams params_;
  Eigen::Matrix3d eq17_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d forces_ = Eigen::Matrix3d::Zero();
  double p_chi_v_ = 0, p_gamma_v_ = 0;  // Pa m^3
  double liquid_m3_ = 0;
  std::size_t count_ = 0;
};

}  // namespace pendular::wet
