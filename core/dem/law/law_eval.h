// The contact law's elastic parts for one pair, for code outside the kernels (VTK records, tests,
// setup): the same sub-model templates (dem/law/*.h) evaluated with T = double.
#pragma once

#include "dem/law/law_params.h"

namespace pendular::dem {

// Elastic normal repulsion at overlap_m > 0, N (no damping).
double normal_force_n(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m);
// Contact stiffness (the tangent d fn / d overlap), N/m.
double normal_stiffness_n_per_m(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m);
// Tangential spring stiffness, N/m.
double tangential_stiffness_n_per_m(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m);
// Leapfrog stability of a sphere of radius r and mass m (Scene::critical_timestep_s's per-sphere term), s.
double critical_timestep_s(ContactLaw law, const LawParams& p, double radius_m, double mass_kg);

}  // namespace pendular::dem
