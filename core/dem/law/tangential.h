// Tangential sub-models: an incremental elastic-plastic Coulomb slider whose spring stiffness a
// model chooses. The stored shear force is first carried with the contact frame (projected on the
// new tangent plane, magnitude kept), then incremented by ks times the tangential slip, then capped
// at mu times the normal force.
#pragma once

#include "dem/lanes.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_linear.h"
#include "dem/law/slider.h"

namespace pendular::dem::detail {
namespace {

// The Coulomb slider with stiffness ks: the shared spring-slider (slider.h) at mu = tan(phi), on the
// tangential slip vt. Returns the total tangential force on sphere 1 (spring + damping); the spring
// part is written back to fs.
template <class T>
inline V3T<T> coulomb_slider(const LawParams& p, T ks, V3T<T> normal, V3T<T> vt, double dt_s, T fn, V3T<T> damping,
                             MaskOf<T> live, V3T<T>& fs) {
  return spring_slider(p.friction_coefficient, ks, normal, vt, dt_s, fn, damping, live, fs);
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
