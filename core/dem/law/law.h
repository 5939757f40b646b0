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

template <class Normal, class Tangential, class Damping, class Rolling>
struct Law {
  using NormalModel = Normal;
  using TangentialModel = Tangential;
  using DampingModel = Damping;
  using RollingModel = Rolling;
  // The pair's effective mass is needed (pair damping, rolling dashpot).
  static constexpr bool kNeedsMass = Damping::kActive || Rolling::kActive;

  // The force and moments for a pair in contact (g.overlap > 0; lanes apart are computed too and
  // discarded by the caller). fs: the shear spring, fr: the rolling spring (Rolling::kActive).
  template <class T>
  static PairOut<T> apply(const LawParams& p, const Contact<T>& g, T meff, double dt_s, V3T<T>& fs, V3T<T>& fr) {
    const NormalState<T> n = Normal::eval(p, g.r1, g.r2, g.overlap);
    const T vn = g.normal_velocity;
    const V3T<T> vt = g.relative_velocity - vn * g.normal;
    const T fn = n.fn + Damping::normal(p, meff, vn);
    const T ks = Tangential::stiffness(p, n, g.r1, g.r2, g.overlap);
    const V3T<T> ft = coulomb_slider(p, ks, g.normal, vt, dt_s, fn, Damping::tangential(p, meff, vt), fs);
    PairOut<T> out;
    out.force_on_1 = ft - fn * g.normal;
    out.n_cross_ft = cross(g.normal, ft);
    if constexpr (Rolling::kActive) {
      out.rolling_on_1 = Rolling::update(p, g, n, meff, fn, dt_s, fr);
    } else {
      (void)fr;
      out.rolling_on_1 = zero3<T>();
    }
    return out;
  }

  // Measuring-step quantities of a contact: the normal tangent stiffness (the stress servo's
  // gain) and the elastic energy of the normal, shear and rolling springs.
  static double servo_stiffness(const LawParams& p, double r1, double r2, double overlap) {
    return Normal::tangent_stiffness(Normal::eval(p, r1, r2, overlap), overlap);
  }
  static double elastic_energy(const LawParams& p, double r1, double r2, double overlap, const V3T<double>& fs,
                               const V3T<double>& fr) {
    const NormalState<double> n = Normal::eval(p, r1, r2, overlap);
    double e = Normal::energy(n, overlap) + 0.5 * dot(fs, fs) / Tangential::stiffness(p, n, r1, r2, overlap);
    if constexpr (Rolling::kActive) e += 0.5 * dot(fr, fr) / (p.rolling_stiffness_ratio * n.kn);
    return e;
  }
};

}  // namespace
}  // namespace pendular::dem::detail
