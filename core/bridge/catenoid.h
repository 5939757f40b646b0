// The exact bridge at zero suction: for u* = 0 the Laplace-Young profile is a catenoid,
// zeta = C cosh(t / C) with t = z - z_neck and C = F* (Eq. 6 with u* = 0), so every output of
// Sections 2.1-2.2 has a closed form. Templated on the number type so that a test or a benchmark
// can evaluate it in extended precision (e.g. boost::multiprecision::cpp_bin_float_50) and use it
// as the exact reference of the accuracy contract (accuracy.h).
//
// Closed forms, with a = delta1 + theta, b = delta2 + theta, the profile from t0 = -C asinh(cot a)
// to tf = C asinh(cot b), and P(t) = t/2 + C sinh(2t/C)/4:
//   C = sin(delta1) sin(a) / r;  delta2: the physical root of sin(delta2) sin(b) = C (delta2.h's
//   product form with u* = 0);  z_f = tf - t0;  profile volume pi C^2 [P];  S* = 2 pi C [P];
//   pi_rr = pi C z_f;  pi_zz = S* - 2 pi_rr;  neck = C;  d*, V*, E* from Eqs. (7), (8), (12).
// Domain: r >= 1, theta in [0, pi/2), delta1 in (0, pi/2 - theta]. Exact up to the rounding of
// Real (the only subtraction that cancels, V* = profile - caps, is done in Real).
#pragma once

#include <cmath>

#include "bridge/state.h"

namespace pendular::bridge {

template <class Real>
struct CatenoidBridge {
  Real delta2_rad, zf, dstar, vstar, fstar, sstar, pi_rr, pi_zz, estar, neck_radius;
};

template <class Real>
CatenoidBridge<Real> catenoid(Real r, Real theta_rad, Real delta1_rad, Real pi) {
  using std::asin;
  using std::cos;
  using std::log;
  using std::sin;
  using std::sinh;
  using std::sqrt;
  const auto asinh_ = [](Real x) { return x >= 0 ? log(x + sqrt(x * x + 1)) : -log(-x + sqrt(x * x + 1)); };
  const Real a = delta1_rad + theta_rad;
  const Real c = sin(delta1_rad) * sin(a) / r;
  const Real ca = cos(theta_rad), sb = sin(theta_rad);
  // sin^2(delta2) = 2C^2 / (b^2 + 2aC + b sqrt(b^2 + 4aC - 4C^2)) with a = cos(theta), b = sin(theta).
  const Real y = 2 * c * c / (sb * sb + 2 * ca * c + sb * sqrt(sb * sb + 4 * ca * c - 4 * c * c));
  const Real d2 = asin(sqrt(y));
  const Real b = d2 + theta_rad;
  const Real t0 = -c * asinh_(cos(a) / sin(a)), tf = c * asinh_(cos(b) / sin(b));
  const auto p = [&](Real t) { return t / 2 + c * sinh(2 * t / c) / 4; };
  CatenoidBridge<Real> out;
  out.delta2_rad = d2;
  out.fstar = c;
  out.neck_radius = c;
  out.zf = tf - t0;
  const Real profile_volume = pi * c * c * (p(tf) - p(t0));
  out.sstar = 2 * pi * c * (p(tf) - p(t0));
  out.pi_rr = pi * c * out.zf;
  out.pi_zz = out.sstar - 2 * out.pi_rr;
  const Real h1 = 2 * sin(delta1_rad / 2) * sin(delta1_rad / 2), h2 = 2 * sin(d2 / 2) * sin(d2 / 2);  // 1 - cos
  out.dstar = out.zf - h1 / r - h2;
  out.vstar = profile_volume - pi / (3 * r * r * r) * h1 * h1 * (3 - h1) - pi / 3 * h2 * h2 * (3 - h2);
  out.estar = out.sstar - 2 * pi * ca * (h1 / (r * r) + h2);
  return out;
}


// The catenoid as a BridgeState with every output the accuracy contract covers, evaluated in Real
// and rounded to double once: the u* = 0 reference of the contract's tests and of contract_bench.
template <class Real>
BridgeState catenoid_state(double r, double theta_rad, double delta1_rad, Real pi) {
  using std::sin;
  const Real qr(r), d1(delta1_rad);
  const CatenoidBridge<Real> c = catenoid<Real>(qr, Real(theta_rad), d1, pi);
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

}  // namespace pendular::bridge
