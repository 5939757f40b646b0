#include "wet/wet_stress.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bridge/meniscus_stress.h"
#include "bridge/scaling.h"
#include "capillary/capillary_pair.h"

namespace pendular::wet {
namespace {
constexpr double kPi = std::numbers::pi;
// 1 - cos d without cancellation for small filling angles.
double one_minus_cos(double d) {
  const double s = std::sin(0.5 * d);
  return 2 * s * s;
}
}  // namespace

bridge::BridgeState bridge_state_from_table(const tables::BridgeValues& v, double r, double theta_deg,
                                            double ustar, double dstar) {
  bridge::BridgeState b;
  if (v.status != tables::LookupStatus::bridge) {
    b.message = std::string("no bridge in the table: ") + tables::to_string(v.status);
    return b;
  }
  b.status = bridge::Status::ok;
  b.r = r;
  b.theta_rad = theta_deg * kPi / 180;
  b.ustar = ustar;
  b.delta1_rad = v.delta1_rad;
  b.delta2_rad = v.delta2_rad;
  b.dstar = dstar;
  b.vstar = v.vstar;
  b.fstar = v.fstar;
  b.sstar = v.sstar;
  b.pi_rr = v.pi_rr;
  b.pi_zz = v.pi_zz;
  b.contact_radius1 = std::sin(v.delta1_rad) / r;
  b.contact_radius2 = std::sin(v.delta2_rad);
  b.cap_area1 = 2 * kPi * one_minus_cos(v.delta1_rad) / (r * r);
  b.cap_area2 = 2 * kPi * one_minus_cos(v.delta2_rad);
  b.physical = v.vstar > 0 && dstar >= 0;
  return b;
}

double mean_pa(const Eigen::Matrix3d& s) noexcept { return s.trace() / 3; }
double deviator_pa(const Eigen::Matrix3d& s) noexcept { return s(2, 2) - 0.5 * (s(0, 0) + s(1, 1)); }
double stress_ratio(double p_pa, double q_pa) noexcept { return p_pa == 0 ? 0.0 : std::abs(q_pa / p_pa); }

WetStress::WetStress(const capillary::CapillaryParams& p) : params_(p) {}

void WetStress::clear() noexcept {
  eq17_.setZero();
  forces_.setZero();
  p_chi_v_ = p_gamma_v_ = liquid_m3_ = 0;
  count_ = 0;
}

bool WetStress::add(double r1_m, double r2_m, const Eigen::Vector3d& l12_m, const tables::BridgeValues& v) {
  if (params_.mode == capillary::MeniscusMode::dry || v.status != tables::LookupStatus::bridge) return false;
  const double len = l12_m.norm();
  if (!(std::isfinite(len) && len > 0 && std::isfinite(r1_m) && std::isfinite(r2_m) && r1_m > 0 && r2_m > 0))
    return false;
  const capillary::PairStar s = capillary::pair_star(params_, r1_m, r2_m, len - r1_m - r2_m);
  const bridge::BridgeState b = bridge_state_from_table(v, s.r, params_.theta_deg, s.ustar, s.dstar);
  // Meniscus frame e_z: small -> large centre (only u (x) u enters, but keep it honest).
  const Eigen::Vector3d u = (r1_m <= r2_m ? 1.0 : -1.0) * l12_m / len;
  eq17_ += bridge::meniscus_stress_times_volume(b, s.r2_m, params_.suction_pa, params_.gamma_n_per_m, u);
  p_chi_v_ += bridge::p_chi_times_volume(b, s.r2_m, params_.suction_pa);
  p_gamma_v_ += bridge::p_gamma_times_volume(b, s.r2_m, params_.gamma_n_per_m);
  // Love-Weber with the DEM's own branch (overlap included), as core/dem would accumulate it:
  // f2 = -F l12/|l12| (attraction), f2 (x) l12 = -F l12 (x) l12 / |l12|.
  const double force_n = 2 * kPi * params_.gamma_n_per_m * s.r2_m * v.fstar;
  forces_ -= (force_n / len) * (l12_m * l12_m.transpose());
  liquid_m3_ += bridge::volume_m3(v.vstar, s.r2_m);
  ++count_;
  return true;
}

tables::LookupStatus WetStress::add_pair(double r1_m, double r2_m, const Eigen::Vector3d& l12_m) {
  if (params_.table == nullptr) return tables::LookupStatus::out_of_domain;
  const capillary::PairStar s = capillary::pair_star(params_, r1_m, r2_m, l12_m.norm() - r1_m - r2_m);
  const tables::BridgeValues v = params_.table->lookup(s.r, s.ustar, s.dstar);
  if (v.status == tables::LookupStatus::bridge) add(r1_m, r2_m, l12_m, v);
  return v.status;
}

CapillaryStressReport WetStress::report(double volume_m3) const {
  if (!(std::isfinite(volume_m3) && volume_m3 > 0))
    throw std::invalid_argument("WetStress::report: volume_m3 must be finite and > 0, got " +
                                std::to_string(volume_m3));
  CapillaryStressReport r;
  r.menisci = count_;
  r.liquid_volume_m3 = liquid_m3_;
  r.sigma_cap_pa = eq17_ / volume_m3;
  r.sigma_cap_forces_pa = forces_ / volume_m3;
  r.p_cap_pa = mean_pa(r.sigma_cap_pa);
  r.q_cap_pa = deviator_pa(r.sigma_cap_pa);
  r.eta_cap = stress_ratio(r.p_cap_pa, r.q_cap_pa);
  r.p_chi_pa = p_chi_v_ / volume_m3;
  r.p_gamma_pa = p_gamma_v_ / volume_m3;
  r.p_cap_forces_pa = mean_pa(r.sigma_cap_forces_pa);
  r.q_cap_forces_pa = deviator_pa(r.sigma_cap_forces_pa);
  r.eta_cap_forces = stress_ratio(r.p_cap_forces_pa, r.q_cap_forces_pa);
  return r;
}

}  // namespace pendular::wet
