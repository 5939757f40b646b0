// Normal sub-models with a linear spring on the overlap (fn = kn overlap).
#pragma once

#include <cmath>
#include <numbers>

#include "dem/lanes.h"
#include "dem/law/law_params.h"

namespace pendular::dem::detail {
namespace {

// What a normal model hands the others: its elastic force and its contact stiffness.
template <class T>
struct NormalState {
  T fn;  // elastic repulsion, N (damping is added by the damping model)
  T kn;  // contact stiffness, N/m: the tangential springs (ks = P kn) and the rolling spring scale with it
  T a;   // contact radius, m (Hertzian models; unused, and never computed, by the linear ones)
};

// Every normal model: eval(p, r1, r2, reduced, overlap) with reduced = R* (law/geometry.h's
// reduced_radius, which the kernels may load from the pair list's cache), and
// kStiffnessFromRadii: kn depends on the radii only (not on the overlap), so that per-pair
// constants built on it (the rolling dashpot) can be computed once at the list build.

// Yade FrictMat: kn = 2 Y R1 R2 / (R1 + R2) (its own order of products: not 2 Y R*, which would
// round differently from every result computed so far).
struct YoungLinearNormal {
  static constexpr bool kStiffnessFromRadii = true;
  template <class T>
  static NormalState<T> eval(const LawParams& p, T r1, T r2, T /*reduced*/, T overlap) {
    const T kn = 2.0 * p.young_pa * r1 * r2 / (r1 + r2);
    return {kn * overlap, kn, Lanes<T>::zero()};
  }
  // d fn / d overlap (the stress servo's gain).
  template <class T> static T tangent_stiffness(const NormalState<T>& s, T) { return s.kn; }
  template <class T> static T energy(const NormalState<T>& s, T overlap) { return 0.5 * s.kn * overlap * overlap; }
  // Leapfrog stability of a sphere of radius r and mass m against an equal one:
  // sqrt(3 m / (4 pi kn(r, r))), Yade's P-wave step r sqrt(rho / Y).
  static double critical_timestep_s(const LawParams& p, double r, double m) {
    const double k = 2.0 * p.young_pa * r * r / (r + r);
    return std::sqrt(3.0 * m / (4.0 * std::numbers::pi * k));
  }
};

// LAMMPS gran/hooke: one kn for every pair.
struct ConstantLinearNormal {
  static constexpr bool kStiffnessFromRadii = true;
  template <class T>
  static NormalState<T> eval(const LawParams& p, T, T, T, T overlap) {
    const T kn = Lanes<T>::zero() + p.kn_n_per_m;
    return {kn * overlap, kn, Lanes<T>::zero()};
  }
  template <class T> static T tangent_stiffness(const NormalState<T>& s, T) { return s.kn; }
  template <class T> static T energy(const NormalState<T>& s, T overlap) { return 0.5 * s.kn * overlap * overlap; }
  static double critical_timestep_s(const LawParams& p, double, double m) {
    return std::sqrt(3.0 * m / (4.0 * std::numbers::pi * p.kn_n_per_m));
  }
};

}  // namespace
}  // namespace pendular::dem::detail
