// The frame-carried spring-dashpot-slider that the tangential and the rolling sub-models share:
// a stored spring force is first carried with the contact frame (projected on the new tangent
// plane, magnitude kept), then incremented by k dt times a tangent velocity, then, with a dashpot
// force beside it, capped at mu times the normal force. One expression, so that the shear and the
// rolling springs (and the scalar rows and every lane width) compute it alike.
#pragma once

#include "dem/lanes.h"

namespace pendular::dem::detail {
namespace {

// Returns the total force (spring + damping); the spring part is written back to spring. The frame
// carry's exact factor sqrt(|s|^2 / (|s|^2 - sn^2)) is replaced by its expansion 1 + sn^2 / (2 |s|^2)
// (the normal tilts by ~|dv| dt / d per step: relative error O(tilt^4)): one division instead of a
// square root and a division, and no branch (the tiny term guards s = 0). The cap is a branch (most
// contacts stick): for lanes, taken when any lane slides, and then a select; the expressions are
// the same, so a lane's result does not depend on its neighbours. `live`: the lanes whose result
// the caller keeps (a pair apart has no normal force, so its lane would always "slide").
template <class T>
inline V3T<T> spring_slider(double mu, T k, V3T<T> normal, V3T<T> v, double dt_s, T fn, V3T<T> damping,
                            MaskOf<T> live, V3T<T>& spring) {
  V3T<T> s = spring;
  const T sn = dot(s, normal);
  const T factor = 1.0 + 0.5 * sn * sn / (dot(s, s) + 1e-300);
  s = factor * (s - sn * normal);
  s = s + (k * dt_s) * v;
  V3T<T> total = s + damping;
  const T limit = mu * Lanes<T>::select(fn > 0.0, fn, Lanes<T>::zero());
  const T t2 = dot(total, total);
  const auto slide = t2 > limit * limit;
  if (Lanes<T>::any(slide & live)) {
    const T scale = limit / Lanes<T>::sqrt(t2);
    if constexpr (kScalar<T>) {
      total = scale * total;
      s = total - damping;
    } else {
      total = select<T>(slide, scale * total, total);
      s = select<T>(slide, total - damping, s);
    }
  }
  spring = s;
  return total;
}

}  // namespace
}  // namespace pendular::dem::detail
