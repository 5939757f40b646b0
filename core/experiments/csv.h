// CSV output of protocol time series.
#pragma once

#include <string>
#include <vector>

#include "experiments/swcc.h"
#include "experiments/triaxial.h"

namespace pendular::experiments {

// Header: step,time_s,axial_strain,volumetric_strain,sigma_axial_pa,sigma_lateral_x_pa,
// sigma_lateral_y_pa,p_pa,q_pa,porosity,coordination,unbalanced,p_cont_pa,q_cont_pa,saturation,menisci,
// p_cap_pa,q_cap_pa,p_chi_pa,p_gamma_pa,p_cap_forces_pa,pairs_without_bridge (wet columns zero when
// dry). Throws std::runtime_error.
void write_triaxial_csv(const std::string& path, const std::vector<TriaxialRecord>& records);

// Header: suction_pa,saturation,menisci,porosity,coordination,p_pa,q_pa,p_cap_pa,q_cap_pa,p_chi_pa,
// p_gamma_pa,p_cap_forces_pa,overlapping_menisci_fraction,unbalanced,steps,converged,
// pairs_without_bridge (one row per suction, path order; saturation as a fraction). Throws
// std::runtime_error.
void write_swcc_csv(const std::string& path, const std::vector<SwccRecord>& records);

}  // namespace pendular::experiments
