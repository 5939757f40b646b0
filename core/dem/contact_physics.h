// Physics of one interaction (Yade's IPhys role): stiffnesses and friction from material
// parameters, as stateless stiffness policies. The law parameters are one plain struct.
#pragma once

namespace pendular::dem {

struct LawParams {
  double young_pa = 50e6;             // Y of the FrictMat convention
  double kn_n_per_m = 1450.0;         // used only by ConstantStiffness
  double stiffness_ratio = 0.5;       // P = ks / kn
  double friction_coefficient = 0.57735026918962576;  // tan(30 deg)
  double gamma_n_per_s = 0.0;         // viscous damping (times effective mass), ViscousDamping only
  double gamma_t_per_s = 0.0;
};

struct ContactPhysics {
  double kn_n_per_m;
  double ks_n_per_m;
};

// Yade FrictMat: kn = 2 Y R1 R2 / (R1 + R2).
struct YoungStiffness {
  static ContactPhysics physics(const LawParams& p, double r1_m, double r2_m) {
    const double kn = 2.0 * p.young_pa * r1_m * r2_m / (r1_m + r2_m);
    return {kn, p.stiffness_ratio * kn};
  }
};

// LAMMPS gran/hooke: one kn for all pairs.
struct ConstantStiffness {
  static ContactPhysics physics(const LawParams& p, double, double) {
    return {p.kn_n_per_m, p.stiffness_ratio * p.kn_n_per_m};
  }
};

}  // namespace pendular::dem
