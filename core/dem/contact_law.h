// The law (Yade's LawFunctor role): composes physics, normal, tangential and damping kernels into
// the force on one interaction. Instantiated per law at compile time.
#pragma once

#include "dem/contact_models.h"

namespace pendular::dem {

struct PairForce {
  V3 force_on_1;     // N; particle 2 receives the opposite
  V3 n_cross_ft;     // n x tangential force; torque on particle k is r_k times this
};

template <class Stiffness, class Damping>
struct FrictionalLaw {
  using DampingModel = Damping;
  static ContactPhysics physics(const LawParams& p, double r1_m, double r2_m) {
    return Stiffness::physics(p, r1_m, r2_m);
  }
  // meff_kg is used only by pair damping.
  static PairForce apply(const LawParams& p, const ContactGeometry& g, double meff_kg, double dt_s,
                         PairState& s) {
    const ContactPhysics ph = Stiffness::physics(p, g.r1_m, g.r2_m);
    const double vn = g.normal_velocity;
    const V3 vt = g.relative_velocity - vn * g.normal;
    const double fn = LinearNormal::force(ph, g) + Damping::normal(p, meff_kg, vn);
    const V3 ft = CoulombSlider::update(p, ph, g.normal, vt, dt_s, fn, Damping::tangential(p, meff_kg, vt), s);
    PairForce out;
    out.force_on_1 = ft - fn * g.normal;
    out.n_cross_ft = cross(g.normal, ft);
    return out;
  }
};

// The paper's law: Y-based kn, ks = P kn, Coulomb slider, no pair damping (local damping instead).
using PaperLaw = FrictionalLaw<YoungStiffness, NoPairDamping>;
// The peer-bench law: constant kn, viscous normal and tangential damping.
using PeerLaw = FrictionalLaw<ConstantStiffness, ViscousDamping>;

}  // namespace pendular::dem
