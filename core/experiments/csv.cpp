#include "experiments/csv.h"

#include <cstdio>
#include <stdexcept>

namespace pendular::experiments {

void write_triaxial_csv(const std::string& path, const std::vector<TriaxialRecord>& records) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f,
               "step,time_s,axial_strain,volumetric_strain,sigma_axial_pa,sigma_lateral_x_pa,sigma_lateral_y_pa,"
               "p_pa,q_pa,porosity,coordination,unbalanced,p_cont_pa,q_cont_pa,saturation,menisci,p_cap_pa,q_cap_pa,"
               "p_chi_pa,p_gamma_pa,p_cap_forces_pa,pairs_without_bridge\n");
  for (const auto& r : records) {
    std::fprintf(f,
                 "%lld,%.9e,%.6f,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.4f,%.5f,%.3f,%.3f,%.6g,%zu,%.4f,%.4f,%.4f,%.4f,"
                 "%.4f,%zu\n",
                 static_cast<long long>(r.step), r.time_s, r.axial_strain, r.volumetric_strain, r.sigma_axial_pa,
                 r.sigma_lateral_x_pa, r.sigma_lateral_y_pa, r.p_pa, r.q_pa, r.porosity, r.coordination, r.unbalanced,
                 r.p_cont_pa, r.q_cont_pa, r.saturation, r.menisci, r.p_cap_pa, r.q_cap_pa, r.p_chi_pa, r.p_gamma_pa,
                 r.p_cap_forces_pa, r.pairs_without_bridge);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error writing " + path);
}

void write_swcc_csv(const std::string& path, const std::vector<SwccRecord>& records) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f,
               "suction_pa,saturation,menisci,porosity,coordination,p_pa,q_pa,p_cap_pa,q_cap_pa,p_chi_pa,p_gamma_pa,"
               "p_cap_forces_pa,overlapping_menisci_fraction,unbalanced,steps,converged,pairs_without_bridge\n");
  for (const auto& r : records) {
    std::fprintf(f, "%.9g,%.9g,%zu,%.6f,%.5f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.6f,%.6f,%lld,%d,%zu\n", r.suction_pa,
                 r.saturation, r.menisci, r.porosity, r.coordination, r.p_pa, r.q_pa, r.p_cap_pa, r.q_cap_pa,
                 r.p_chi_pa, r.p_gamma_pa, r.p_cap_forces_pa, r.overlapping_menisci_fraction, r.unbalanced,
                 static_cast<long long>(r.steps), r.converged ? 1 : 0, r.pairs_without_bridge);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error writing " + path);
}

}  // namespace pendular::experiments
