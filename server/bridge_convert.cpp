#include "bridge_convert.h"

#include <cmath>

#include "bridge/scaling.h"
#include "bridge/validate.h"
#include "format.h"

namespace pendular::server {

std::optional<bridge::InputError> resolve(const pendular::v1::BridgeConditions& c, const std::string& prefix,
                                          Resolved& out) {
  out = Resolved{};
  out.theta_deg = c.theta_deg();
  if (auto e = bridge::validate_theta_deg(c.theta_deg()))
    return bridge::InputError{prefix + ".theta_deg", e->message};
  switch (c.pair_case()) {
    case pendular::v1::BridgeConditions::kDimensionless: {
      const auto& d = c.dimensionless();
      if (auto e = bridge::validate_r(d.r())) return bridge::InputError{prefix + ".dimensionless.r", e->message};
      if (auto e = bridge::validate_ustar(d.ustar()))
        return bridge::InputError{prefix + ".dimensionless.ustar", e->message};
      out.r = d.r();
      out.ustar = d.ustar();
      return std::nullopt;
    }
    case pendular::v1::BridgeConditions::kDimensional: {
      const auto& d = c.dimensional();
      const std::string p = prefix + ".dimensional.";
      for (auto [name, v] : {std::pair{"r1_m", d.r1_m()}, std::pair{"r2_m", d.r2_m()}})
        if (!std::isfinite(v) || v <= 0 || v > 1.0)
          return bridge::InputError{p + name, p + name + " must be in (0, 1] m, got " + format_number(v)};
      if (!std::isfinite(d.suction_pa()) || d.suction_pa() < 0 || d.suction_pa() > 1e9)
        return bridge::InputError{p + "suction_pa", p + "suction_pa must be in [0, 1e9] Pa, got " + format_number(d.suction_pa())};
      const double gamma = d.gamma_n_per_m() == 0 ? kDefaultGammaNPerM : d.gamma_n_per_m();
      if (!std::isfinite(gamma) || gamma <= 0 || gamma > 10)
        return bridge::InputError{p + "gamma_n_per_m",
                                  p + "gamma_n_per_m must be in (0, 10] N/m, got " + format_number(d.gamma_n_per_m())};
      const double big = std::max(d.r1_m(), d.r2_m()), small = std::min(d.r1_m(), d.r2_m());
      out.r = big / small;
      out.ustar = bridge::ustar_of(d.suction_pa(), big, gamma);
      out.dimensional = true;
      out.r2_m = big;
      out.gamma_n_per_m = gamma;
      out.suction_pa = d.suction_pa();
      if (auto e = bridge::validate_r(out.r))
        return bridge::InputError{p + "r1_m", "the radius ratio r2_m/r1_m " + e->message.substr(e->message.find("must"))};
      if (auto e = bridge::validate_ustar(out.ustar))
        return bridge::InputError{p + "suction_pa", "suction_pa * r2_m / gamma_n_per_m (u*) " +
                                                        e->message.substr(e->message.find("must"))};
      return std::nullopt;
    }
    case pendular::v1::BridgeConditions::PAIR_NOT_SET:
      break;
  }
  return bridge::InputError{prefix, prefix + " must give either dimensionless {r, ustar} or dimensional "
                                             "{r1_m, r2_m, suction_pa, gamma_n_per_m}"};
}

void to_proto(const bridge::BridgeState& s, const Resolved& res, const std::string& method,
              pendular::v1::Bridge* out) {
  out->set_r(s.r);
  out->set_theta_deg(res.theta_deg);
  out->set_ustar(s.ustar);
  out->set_delta1_deg(s.delta1_deg());
  out->set_delta2_deg(s.delta2_deg());
  out->set_distance(s.dstar);
  out->set_volume(s.vstar);
  out->set_force(s.fstar);
  out->set_surface(s.sstar);
  out->set_pi_rr(s.pi_rr);
  out->set_pi_zz(s.pi_zz);
  out->set_energy(s.estar);
  out->set_neck_radius(s.neck_radius);
  out->set_physical(s.physical);
  out->set_method(method);
  if (res.dimensional) {
    out->set_force_n(bridge::force_n(s.fstar, res.r2_m, res.gamma_n_per_m));
    out->set_volume_m3(bridge::volume_m3(s.vstar, res.r2_m));
    out->set_distance_m(bridge::length_m(s.dstar, res.r2_m));
  }
}

void to_proto(const bridge::BridgeState& s, pendular::v1::BridgeGeometry* out) {
  out->set_contact_radius1(s.contact_radius1);
  out->set_contact_radius2(s.contact_radius2);
  out->set_cap_area1(s.cap_area1);
  out->set_cap_area2(s.cap_area2);
  out->set_z_f(s.zf);
  out->set_status(bridge::to_string(s.status));
  out->set_message(s.message);
}

}  // namespace pendular::server
