// Macroscopic measurements of a scene. Stress-type quantities read the last measuring step
// (Scene::step(true)); geometric ones read the current state.
#pragma once

#include <Eigen/Dense>

#include "dem/scene.h"

namespace pendular::dem {

double solid_volume_m3(const Particles& p);
double porosity(const Scene& s);  // 1 - solid volume / cell volume (overlaps neglected)
// Love-Weber stress of one force type / of all types (compression positive), Pa.
Eigen::Matrix3d stress_pa(const Scene& s, ForceType t);
Eigen::Matrix3d total_stress_pa(const Scene& s);
double coordination_number(const Scene& s);  // 2 contacts / particles
// Mean net force per particle over mean contact force (Yade's unbalancedForce); 1 if no contact.
double unbalanced_force_ratio(const Scene& s);
double kinetic_energy_j(const Particles& p);  // translational (fluctuating) + rotational
// Small-strain tensor of the cell relative to a reference cell matrix: sym(h h0^-1) - I.
Eigen::Matrix3d cell_strain(const PeriodicCell& cell, const Eigen::Matrix3d& h0);

}  // namespace pendular::dem
