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

}  // namespace pendular::bridge
