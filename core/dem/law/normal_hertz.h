// Hertz normal force between elastic spheres (E, nu of the spheres):
//   fn = 4/3 E* sqrt(R*) overlap^{3/2} = 4/3 E* a overlap,  a = sqrt(R* overlap) the contact radius,
//   E* = E / (2 (1 - nu^2)),  R* = R1 R2 / (R1 + R2);  d fn / d overlap = 2 E* a.
// Its contact stiffness (for the rolling spring) is that tangent, 2 E* a; the Mindlin tangential
// model (tangential_mindlin.h) reads the same contact radius. Elastic energy: 2/5 fn overlap.
#pragma once

#include <cmath>
#include <numbers>

#include "dem/lanes.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_linear.h"

namespace pendular::dem::detail {
namespace {

struct HertzNormal {
  static constexpr bool kStiffnessFromRadii = false;  // kn = 2 E* a grows with the overlap
  static double effective_modulus_pa(const LawParams& p) {
    return p.young_pa / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
  }
  // Contact radius a = sqrt(R* overlap) (0 apart: the lanes evaluate pairs apart too).
  template <class T>
  static T contact_radius(T reduced, T overlap) {
    return Lanes<T>::sqrt(reduced * Lanes<T>::select(overlap > 0.0, overlap, Lanes<T>::zero()));
  }
  template <class T>
  static NormalState<T> eval(const LawParams& p, T, T, T reduced, T overlap) {
    const double es = effective_modulus_pa(p);
    const T a = contact_radius(reduced, overlap);
    const T tangent = 2.0 * es * a;
    return {(2.0 / 3.0) * tangent * overlap, tangent, a};
  }
  template <class T> static T tangent_stiffness(const NormalState<T>& s, T) { return s.kn; }
  template <class T> static T energy(const NormalState<T>& s, T overlap) { return 0.4 * s.fn * overlap; }
  // The Rayleigh-wave step of a sphere, pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)):
  // the usual bound for Hertzian contacts (it does not depend on the overlap).
  static double critical_timestep_s(const LawParams& p, double r, double m) {
    const double rho = m / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const double g = p.young_pa / (2.0 * (1.0 + p.poisson_ratio));
    return std::numbers::pi * r * std::sqrt(rho / g) / (0.1631 * p.poisson_ratio + 0.8766);
  }
};

}  // namespace
}  // namespace pendular::dem::detail
