#include "experiments/csv.h"

#include <cstdio>
#include <stdexcept>

namespace pendular::experiments {

void write_triaxial_csv(const std::string& path, const std::vector<TriaxialRecord>& records) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f,
               "step,time_s,axial_strain,volumetric_strain,sigma_axial_pa,sigma_lateral_x_pa,sigma_lateral_y_pa,"
               "p_pa,q_pa,porosity,coordination,unbalanced\n");
  for (const auto& r : records) {
    std::fprintf(f, "%lld,%.9e,%.6f,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.4f,%.5f\n", static_cast<long long>(r.step),
                 r.time_s, r.axial_strain, r.volumetric_strain, r.sigma_axial_pa, r.sigma_lateral_x_pa,
                 r.sigma_lateral_y_pa, r.p_pa, r.q_pa, r.porosity, r.coordination, r.unbalanced);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error writing " + path);
}

}  // namespace pendular::experiments
