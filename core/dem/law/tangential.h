// Tangential sub-models: an incremental elastic-plastic Coulomb slider whose spring stiffness a
// model chooses. The stored shear force is first carried with the contact frame (projected on the
// new tangent plane, magnitude kept), then incremented by ks times the tangential slip, then capped
// at mu times the normal force.
#pragma once

#include "dem/lanes.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_linear.h"

namespace pendular::dem::detail {
namespace {

// The slider with stiffness ks. Returns the total tangential force on sphere 1 (spring + damping);
// the spring part is written back to fs. The frame carry's exact factor sqrt(|fs|^2 / (|fs|^2 -
// fsn^2)) is replaced by its expansion 1 + fsn^2 / (2 |fs|^2) (the normal tilts by ~|dv| dt / d per
// step: relative error O(tilt^4)): one division instead of a square root and a division, and no
// branch (the tiny term guards fs = 0). The cap is a branch for a scalar (most contacts stick) and a
// select for lanes; the expressions are the same.
template <class T>
inline V3T<T> coulomb_slider(const LawParams& p, T ks, V3T<T> normal, V3T<T> vt, double dt_s, T fn, V3T<T> damping,
                             V3T<T>& fs) {
  V3T<T> s = fs;
  const T fsn = dot(s, normal);
  const T factor = 1.0 + 0.5 * fsn * fsn / (dot(s, s) + 1e-300);
  s = factor * (s - fsn * normal);
  s = s + (ks * dt_s) * vt;
  V3T<T> ft = s + damping;
  const T limit = p.friction_coefficient * Lanes<T>::select(fn > 0.0, fn, Lanes<T>::zero());
  const T ft2 = dot(ft, ft);
  if constexpr (kScalar<T>) {
    if (ft2 > limit * limit) {
      const T scale = limit / Lanes<T>::sqrt(ft2);
      ft = scale * ft;
      s = ft - damping;
    }
  } else {
    const auto slide = ft2 > limit * limit;
    const T scale = limit / Lanes<T>::sqrt(ft2);
    ft = select<T>(slide, scale * ft, ft);
    s = select<T>(slide, ft - damping, s);
  }
  fs = s;
  return ft;
}

// ks = P kn (Yade FrictMat, LAMMPS gran/hooke/history's kt = P kn).
struct LinearTangential {
  template <class T>
  static T stiffness(const LawParams& p, const NormalState<T>& n, T, T, T) {
    return p.stiffness_ratio * n.kn;
  }
};

}  // namespace
}  // namespace pendular::dem::detail
