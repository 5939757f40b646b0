// Rolling sub-models (the moment resisting relative rolling of two spheres in contact).
//
// sds, a spring-dashpot-slider on the rolling displacement (as LAMMPS `rolling sds`): with
// R* = R1 R2 / (R1 + R2) and n from sphere 1 to 2, the rolling velocity v_r = R* (w1 - w2) x n
// (tangent to the contact plane) loads a spring F_r (carried with the contact frame as the shear
// spring is) with k_r = rolling_stiffness_ratio kn; a dashpot adds gamma_r v_r with gamma_r =
// rolling_damping_ratio 2 sqrt(k_r m*); the total is capped at rolling_friction fn. The moments are
// -R* n x F_r on sphere 1 and +R* n x F_r on sphere 2 (equal and opposite: no net force, and they
// oppose w1 - w2), at most rolling_friction R* fn in magnitude.
#pragma once

#include "dem/lanes.h"
#include "dem/law/geometry.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_linear.h"
#include "dem/law/slider.h"

namespace pendular::dem::detail {
namespace {

struct NoRolling {
  static constexpr bool kActive = false;
};

struct SdsRolling {
  static constexpr bool kActive = true;
  // Returns the moment on sphere 1; the spring part of F_r is written back to fr.
  template <class T>
  static V3T<T> update(const LawParams& p, const Contact<T>& g, const NormalState<T>& n, T meff, T fn, double dt_s,
                       V3T<T>& fr) {
    const T reduced = g.r1 * g.r2 / (g.r1 + g.r2);
    const V3T<T> vr = reduced * cross(g.w1 - g.w2, g.normal);
    const T kr = p.rolling_stiffness_ratio * n.kn;
    const T gamma = p.rolling_damping_ratio * 2.0 * Lanes<T>::sqrt(kr * meff);
    const V3T<T> damping = gamma * vr;
    const V3T<T> total = spring_slider(p.rolling_friction, kr, g.normal, vr, dt_s, fn, damping, fr);
    return -1.0 * (reduced * cross(g.normal, total));
  }
};

}  // namespace
}  // namespace pendular::dem::detail
