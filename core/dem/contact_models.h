// Sub-models of the contact law, LAMMPS `pair granular` style: small stateless kernels, pure
// functions of LawParams, composed at compile time so the pair loop makes no virtual call.
#pragma once

#include <cmath>

#include "dem/contact_geometry.h"
#include "dem/contact_physics.h"
#include "dem/pair_state.h"

namespace pendular::dem {

// Normal: linear spring on the overlap; magnitude of the repulsion, N.
struct LinearNormal {
  static double force(const ContactPhysics& ph, const ContactGeometry& g) { return ph.kn_n_per_m * g.overlap_m; }
};

// Damping inside the pair. Quasi-static paths use none here and Cundall's local damping in the
// integrator instead.
struct NoPairDamping {
  static constexpr bool kActive = false;
  static double normal(const LawParams&, double, double) { return 0.0; }
  static V3 tangential(const LawParams&, double, V3) { return {0.0, 0.0, 0.0}; }
};

// Viscous: gamma times the effective mass times the relative velocity (gran/hooke/history).
struct ViscousDamping {
  static constexpr bool kActive = true;
  // Extra repulsion when approaching (vn < 0).
  static double normal(const LawParams& p, double meff_kg, double vn) { return -p.gamma_n_per_s * meff_kg * vn; }
  static V3 tangential(const LawParams& p, double meff_kg, V3 vt) { return (p.gamma_t_per_s * meff_kg) * vt; }
};

// Incremental elastic-plastic Coulomb slider. The stored shear force is first carried with the
// contact frame (projected on the new tangent plane, magnitude kept), then incremented by ks times
// the tangential slip, then capped at mu times the normal force. Returns the total tangential
// force on particle 1 (spring + damping); the spring part is written back to the state.
struct CoulombSlider {
  static V3 update(const LawParams& p, const ContactPhysics& ph, V3 normal, V3 vt, double dt_s,
                   double fn_n, V3 damping_n, PairState& s) {
    V3 fs = s.shear_force_n;
    // Carry with the frame: drop the component along the new normal and restore the magnitude.
    // The normal tilts by ~|dv| dt / d per step, so the exact factor sqrt(|fs|^2 / (|fs|^2 - fsn^2))
    // is replaced by its expansion 1 + fsn^2 / (2 |fs|^2) (relative error O(tilt^4)): one division
    // instead of a square root and a division, and no branch (the tiny term guards fs = 0).
    const double fsn = dot(fs, normal);
    const double factor = 1.0 + 0.5 * fsn * fsn / (norm2(fs) + 1e-300);
    fs = factor * (fs - fsn * normal);
    fs = fs + (ph.ks_n_per_m * dt_s) * vt;
    V3 ft = fs + damping_n;
    const double limit = p.friction_coefficient * (fn_n > 0.0 ? fn_n : 0.0);
    const double ft2 = norm2(ft);
    if (ft2 > limit * limit) {
      const double scale = limit / std::sqrt(ft2);
      ft = scale * ft;
      fs = ft - damping_n;
    }
    s.shear_force_n = fs;
    return ft;
  }
};

}  // namespace pendular::dem
