// The exact zero-suction bridge (core/bridge/catenoid.h) in 50-digit arithmetic, as a BridgeState
// with every output the accuracy contract covers: the reference where the arc-length solver is
// itself inexact (a nearly vertical start, delta1 + theta -> 0).
#pragma once

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "bridge/catenoid.h"
#include "bridge/state.h"

namespace pendular::bridge::testing {

inline BridgeState exact_catenoid(double r, double theta_rad, double delta1_rad) {
  using Q = boost::multiprecision::cpp_bin_float_50;
  const Q pi = boost::math::constants::pi<Q>();
  const Q qr(r), d1(delta1_rad);
  const CatenoidBridge<Q> c = catenoid<Q>(qr, Q(theta_rad), d1, pi);
  BridgeState s;
  s.status = Status::ok;
  s.r = r;
  s.theta_rad = theta_rad;
  s.ustar = 0;
  s.delta1_rad = delta1_rad;
  s.delta2_rad = static_cast<double>(c.delta2_rad);
  s.zf = static_cast<double>(c.zf);
  s.dstar = static_cast<double>(c.dstar);
  s.vstar = static_cast<double>(c.vstar);
  s.fstar = static_cast<double>(c.fstar);
  s.sstar = static_cast<double>(c.sstar);
  s.pi_rr = static_cast<double>(c.pi_rr);
  s.pi_zz = static_cast<double>(c.pi_zz);
  s.estar = static_cast<double>(c.estar);
  s.neck_radius = static_cast<double>(c.neck_radius);
  s.contact_radius1 = static_cast<double>(sin(d1) / qr);
  s.contact_radius2 = static_cast<double>(sin(c.delta2_rad));
  s.cap_area1 = static_cast<double>(4 * pi * sin(d1 / 2) * sin(d1 / 2) / (qr * qr));
  s.cap_area2 = static_cast<double>(4 * pi * sin(c.delta2_rad / 2) * sin(c.delta2_rad / 2));
  s.physical = s.vstar > 0 && s.dstar >= 0;
  return s;
}

}  // namespace pendular::bridge::testing
