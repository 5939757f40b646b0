// Internal helpers shared by the solvers (not part of the public API).
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "bridge/state.h"

namespace pendular::bridge::detail {

// 1 - cos(x) without cancellation for small x.
template <class T>
T one_minus_cos(T x) {
  const T s = std::sin(x / 2);
  return 2 * s * s;
}

// Volume of a spherical cap of unit radius and half-angle x: pi/3 (1-cos x)^2 (2 + cos x).
template <class T>
T cap_volume(T x) {
  const T omc = one_minus_cos(x);
  return std::numbers::pi_v<T> / 3 * omc * omc * (3 - omc);
}

// Trigonometric values of the two half-filling angles, computed once per solve.
template <class T>
struct AngleTrig {
  T sin_d, omc;  // sin(delta), 1 - cos(delta)
  explicit AngleTrig(T d) {
    const T sh = std::sin(d / 2), ch = std::cos(d / 2);  // one fused sin/cos of the half angle
    sin_d = 2 * sh * ch;
    omc = 2 * sh * sh;
  }
};

// The absolute tolerance of BridgeState::physical's d* >= 0 test (state.h): Eq. (7) computes d* as
// the difference zf - (1 - cos delta1)/r - (1 - cos delta2), each term with a relative rounding
// of a few ulps, and a bridge solved for a distance (at_distance: TOMS 748 to 2 ulps of delta1)
// keeps a residual of the same order. 64 ulps of the terms' sum: a contact bridge (d* = 0 asked)
// is never declared non-physical by rounding, and a real overlap is far beyond it.
inline double dstar_tolerance(double zf, double cap1, double cap2) noexcept {
  return 64 * std::numeric_limits<double>::epsilon() * (std::abs(zf) + std::abs(cap1) + std::abs(cap2));
}

// Fills the derived outputs from the profile integrals (Eqs. 7, 8, 11, 12, 21, 23).
// zf: axial length; vp = pi int zeta^2 dz; s = 2 pi int zeta sqrt(1+zeta'^2) dz; prr, pzz of Eq. 21.
template <class T>
void fill_state(BridgeState& b, T r, T theta, T ustar, T d1, T d2, const AngleTrig<T>& t1,
                const AngleTrig<T>& t2, T c, T zf, T vp, T s, T prr, T pzz, T neck) {
  const T pi = std::numbers::pi_v<T>;
  const T omc1 = t1.omc, omc2 = t2.omc;
  // Cap volumes pi/3 (1-cos)^2 (2+cos) = pi/3 omc^2 (3 - omc).
  const T cap1 = pi / 3 * omc1 * omc1 * (3 - omc1), cap2 = pi / 3 * omc2 * omc2 * (3 - omc2);
  const T vstar = vp - cap1 / (r * r * r) - cap2;
  const T dstar = zf - omc1 / r - omc2;
  b.r = static_cast<double>(r);
  b.theta_rad = static_cast<double>(theta);
  b.ustar = static_cast<double>(ustar);
  b.delta1_rad = static_cast<double>(d1);
  b.delta2_rad = static_cast<double>(d2);
  b.fstar = static_cast<double>(c);
  b.zf = static_cast<double>(zf);
  b.vstar = static_cast<double>(vstar);
  b.dstar = static_cast<double>(dstar);
  b.sstar = static_cast<double>(s);
  b.pi_rr = static_cast<double>(prr);
  b.pi_zz = static_cast<double>(pzz);
  b.estar = static_cast<double>(ustar * vstar + s - 2 * pi * std::cos(theta) * (omc1 / (r * r) + omc2));
  b.neck_radius = static_cast<double>(neck);
  b.contact_radius1 = static_cast<double>(t1.sin_d / r);
  b.contact_radius2 = static_cast<double>(t2.sin_d);
  b.cap_area1 = static_cast<double>(2 * pi * omc1 / (r * r));
  b.cap_area2 = static_cast<double>(2 * pi * omc2);
  b.physical = vstar > 0 && dstar >= -dstar_tolerance(static_cast<double>(zf), static_cast<double>(omc1 / r),
                                                      static_cast<double>(omc2));
  b.status = Status::ok;
}

template <class T>
void fill_state(BridgeState& b, T r, T theta, T ustar, T d1, T d2, T c, T zf, T vp, T s, T prr,
                T pzz, T neck) {
  fill_state<T>(b, r, theta, ustar, d1, d2, AngleTrig<T>(d1), AngleTrig<T>(d2), c, zf, vp, s, prr,
                pzz, neck);
}

// Neck radius from Eq. (6) with zeta' = 0: zeta_n + (u*/2) zeta_n^2 = C (stable root form).
template <class T>
T neck_radius(T ustar, T c) {
  return 2 * c / (1 + std::sqrt(1 + 2 * ustar * c));
}

}  // namespace pendular::bridge::detail
