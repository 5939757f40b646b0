// The law (Yade's LawFunctor role): a normal, a tangential, a damping and a rolling sub-model
// composed at compile time into the force and moments of one interaction. Written once over the
// value type T (dem/lanes.h): the scalar rows and the SIMD lanes of every instruction set
// instantiate this same code, so they compute the same expressions.
#pragma once

#include "dem/lanes.h"
#include "dem/law/damping.h"
#include "dem/law/geometry.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_linear.h"
#include "dem/law/rolling.h"
#include "dem/law/tangential.h"

namespace pendular::dem::detail {
namespace {

template <class T>
struct PairOut {
  V3T<T> force_on_1;  // N; sphere 2 receives the opposite
  V3T<T> n_cross_ft;  // n x tangential force: the torque on sphere k is r_k times it
  V3T<T> rolling_on_1;  // rolling moment on sphere 1, N m (sphere 2: the opposite); zero without rolling
};

// The per-pair constants a law reads (those its flags ask for; the others stay unset). The scalar
// rows and the SSE2 and AVX2 lanes load them from the pair list's caches, which the scene fills at
// each list build (and after a change to the particles) with these same expressions
// (Law::pair_constants); the AVX-512 lanes compute them from the kinematics records, which hold
// both radii and inverse masses, because there three divisions and a square root cost less than the
// streams. A cached and a computed value have the same bits.
template <class T>
struct PairConsts {
  T meff;             // reduced mass 1 / (1/m1 + 1/m2), kg (kNeedsMass)
  T reduced_radius;   // R* = R1 R2 / (R1 + R2), m (kNeedsReducedRadius)
  T rolling_damping;  // the rolling dashpot's coefficient, kg/s (kCachesRollingDamping)
};

template <class Normal, class Tangential, class Damping, class Rolling>
struct Law {
  using NormalModel = Normal;
  using TangentialModel = Tangential;
  using DampingModel = Damping;
  using RollingModel = Rolling;
  // The rolling dashpot's coefficient depends on the pair only (a normal stiffness set by the
  // radii): computed once per pair at the list build instead of a square root per step.
  static constexpr bool kCachesRollingDamping = Rolling::kActive && Normal::kStiffnessFromRadii;
  // The step needs the pair's reduced mass (pair damping, or a rolling dashpot computed per step).
  static constexpr bool kNeedsMass = Damping::kActive || (Rolling::kActive && !kCachesRollingDamping);
  // The step reads R* (every normal model takes it; only Hertz and the rolling model use it).
  static constexpr bool kNeedsReducedRadius = Rolling::kActive || !Normal::kStiffnessFromRadii;

  // The force and moments for a pair in contact (g.overlap > 0; lanes apart are computed too and
  // discarded by the caller). fs: the shear spring, fr: the rolling spring (Rolling::kActive).
  // Always inlined: with rolling, GCC's size heuristic kept it out of line, so the lanes' Contact,
  // springs and result went through memory at every call (docs/dem.md, "Rolling: the law
  // inlined"); the kernel units' -ffp-contract=off keeps the bits the same either way.
  template <class T>
  [[gnu::always_inline]] static PairOut<T> apply(const LawParams& p, const Contact<T>& g, PairConsts<T> c,
                                                 double dt_s, V3T<T>& fs, V3T<T>& fr) {
    const NormalState<T> n = Normal::eval(p, g.r1, g.r2, c.reduced_radius, g.overlap);
    const T vn = g.normal_velocity;
    const V3T<T> vt = g.relative_velocity - vn * g.normal;
    const T fn = n.fn + Damping::normal(p, c.meff, vn);
    const T ks = Tangential::stiffness(p, n, g.r1, g.r2, g.overlap);
    const V3T<T> ft = coulomb_slider(p, ks, g.normal, vt, dt_s, fn, Damping::tangential(p, c.meff, vt), g.live, fs);
    PairOut<T> out;
    out.force_on_1 = ft - fn * g.normal;
    out.n_cross_ft = cross(g.normal, ft);
    if constexpr (Rolling::kActive) {
      if constexpr (!kCachesRollingDamping) c.rolling_damping = Rolling::dashpot(p, n.kn, c.meff);
      out.rolling_on_1 = Rolling::update(p, g, n, c.reduced_radius, c.rolling_damping, fn, dt_s, fr);
    } else {
      (void)fr;
      out.rolling_on_1 = zero3<T>();
    }
    return out;
  }

  // The cached constants of pair (r1, r2) with inverse masses im1, im2, as the step would compute
  // them (the same expressions in the same order): what Scene stores at each list build.
  static PairConsts<double> pair_constants(const LawParams& p, double r1, double r2, double im1, double im2) {
    PairConsts<double> c{1.0 / (im1 + im2), reduced_radius(r1, r2), 0.0};
    if constexpr (kCachesRollingDamping) c.rolling_damping = cached_rolling_damping(p, r1, r2, c);
    return c;
  }
  // The rolling dashpot of pair (r1, r2) from its c.meff and c.reduced_radius (kCachesRollingDamping).
  template <class T>
  static T cached_rolling_damping(const LawParams& p, T r1, T r2, const PairConsts<T>& c) {
    return Rolling::dashpot(p, Normal::eval(p, r1, r2, c.reduced_radius, Lanes<T>::zero()).kn, c.meff);
  }

  // Measuring-step quantities of a contact: the normal tangent stiffness (the stress servo's
  // gain) and the elastic energy of the normal, shear and rolling springs. Over T as the rest: the
  // scalar rows and the measuring lanes compute the same expressions.
  template <class T>
  static T servo_stiffness(const LawParams& p, T r1, T r2, T overlap) {
    return Normal::tangent_stiffness(Normal::eval(p, r1, r2, reduced_radius(r1, r2), overlap), overlap);
  }
  template <class T>
  static T elastic_energy(const LawParams& p, T r1, T r2, T overlap, const V3T<T>& fs, const V3T<T>& fr) {
    const NormalState<T> n = Normal::eval(p, r1, r2, reduced_radius(r1, r2), overlap);
    T e = Normal::energy(n, overlap) + 0.5 * dot(fs, fs) / Tangential::stiffness(p, n, r1, r2, overlap);
    if constexpr (Rolling::kActive) e = e + 0.5 * dot(fr, fr) / (p.rolling_stiffness_ratio * n.kn);
    return e;
  }
};

}  // namespace
}  // namespace pendular::dem::detail
