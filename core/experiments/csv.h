// CSV output of protocol time series.
#pragma once

#include <string>
#include <vector>

#include "experiments/triaxial.h"

namespace pendular::experiments {

// Header: step,time_s,axial_strain,volumetric_strain,sigma_axial_pa,sigma_lateral_x_pa,
// sigma_lateral_y_pa,p_pa,q_pa,porosity,coordination,unbalanced. Throws std::runtime_error.
void write_triaxial_csv(const std::string& path, const std::vector<TriaxialRecord>& records);

}  // namespace pendular::experiments
