// Rolling sub-models (the moment resisting relative rolling of two spheres in contact).
//
// sds, a spring-dashpot-slider on the rolling displacement (as LAMMPS `rolling sds`): with
// R* = R1 R2 / (R1 + R2) and n from sphere 1 to 2, the rolling velocity v_r = R* (w1 - w2) x n
// (tangent to the contact plane) loads a spring F_r (carried with the contact frame as the shear
// spring is) with k_r = rolling_stiffness_ratio kn; a dashpot adds gamma_r v_r with gamma_r =
// rolling_damping_ratio 2 sqrt(k_r m*); the total is capped at rolling_friction fn. The moments are
// -R* n x F_r on sphere 1 and +R* n x F_r on sphere 2 (equal and opposite: no net force, and they
// oppose w1 - w2), at most rolling_friction R* fn in magnitude. R* and, on a linear normal model,
// gamma_r are per-pair constants the pair list caches (law.h's PairConsts).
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
  // The dashpot's coefficient gamma_r = rolling_damping_ratio 2 sqrt(k_r m*), kg/s, of a pair of
  // contact stiffness kn and reduced mass meff (per pair, when kn depends on the radii only: Law).
  template <class T>
  static T dashpot(const LawParams& p, T kn, T meff) {
    return p.rolling_damping_ratio * 2.0 * Lanes<T>::sqrt(p.rolling_stiffness_ratio * kn * meff);
  }
  // Returns the moment on sphere 1; the spring part of F_r is written back to fr. reduced: R*, m;
  // gamma: dashpot(p, n.kn, m*).
  template <class T>
  static V3T<T> update(const LawParams& p, const Contact<T>& g, const NormalState<T>& n, T reduced, T gamma, T fn,
                       double dt_s, V3T<T>& fr) {
    const V3T<T> vr = reduced * cross(g.w1 - g.w2, g.normal);
    const T kr = p.rolling_stiffness_ratio * n.kn;
    const V3T<T> damping = gamma * vr;
    const V3T<T> total = spring_slider(p.rolling_friction, kr, g.normal, vr, dt_s, fn, damping, g.live, fr);
    // -R* n x F_r, written R* F_r x n: the same bits (a cross product's sign is exact) without a
    // negation per component.
    return reduced * cross(total, g.normal);
  }
};

}  // namespace
}  // namespace pendular::dem::detail
