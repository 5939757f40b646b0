// Mindlin's no-slip tangential stiffness for Hertzian spheres: kt = 8 G* a, a = sqrt(R* overlap) the
// contact radius (NormalState::a, from the Hertz normal model), G* = E / (4 (2 - nu) (1 + nu)) for spheres of one material. The shear force is
// incremented by kt times the slip (the slider of tangential.h) and capped by Coulomb; no
// rescaling of the stored force when the contact radius shrinks (LAMMPS `tangential mindlin`).
#pragma once

#include "dem/lanes.h"
#include "dem/law/law_params.h"
#include "dem/law/tangential.h"

namespace pendular::dem::detail {
namespace {

struct MindlinTangential {
  static double effective_shear_modulus_pa(const LawParams& p) {
    return p.young_pa / (4.0 * (2.0 - p.poisson_ratio) * (1.0 + p.poisson_ratio));
  }
  template <class T>
  static T stiffness(const LawParams& p, const NormalState<T>& n, T, T, T) {
    return 8.0 * effective_shear_modulus_pa(p) * n.a;
  }
};

}  // namespace
}  // namespace pendular::dem::detail
