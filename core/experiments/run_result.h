// The one result of an experiment, whatever its protocol: a summary and a series of records. The
// daemon stores it (as pendular.v1.ResultSummary and SeriesRow, field for field), pendular-run
// writes it, and both print it through the same layout. Every protocol fills the fields it has and
// leaves the others zero. SI units; names say which.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/scene.h"
#include "tables/bridge_table.h"

namespace pendular::experiments {

struct RunSummary {
  std::int64_t particles = 0;
  double porosity_initial = 0;        // triaxial: at the start of loading; else after compaction
  double peak_q_pa = 0, peak_p_pa = 0, phi_peak_deg = 0, residual_q_pa = 0;
  std::int64_t steps = 0;             // all steps, preparation included
  double wall_s = 0;
  double particle_steps_per_s = 0;
  double contacts_per_particle = 0;
  double porosity = 0, p_pa = 0, coordination = 0;  // the prepared (isotropic) or final (swcc) state
  double saturation = 0;              // triaxial: at the start of loading (Table 2); else at the end
  double eta_cont_peak = 0, p_cont_at_peak_pa = 0, q_cont_at_peak_pa = 0;
  double strain_at_peak = 0, residual_p_pa = 0, phi_residual_deg = 0, max_lateral_error = 0;
  double axial_strain_rate_per_s = 0, inertial_number = 0;
  double timestep_s = 0, critical_timestep_s = 0;
  std::int64_t preparation_steps = 0, loading_steps = 0;
  double unbalanced = 0;
  bool converged = false;  // every servo met its tolerance
  bool completed = false;  // the protocol ran to its end (not cancelled, not cut short)
  std::int64_t pairs_without_bridge = 0;  // wet: pairs with no admissible bridge (see WetSummary)
};

// One record of the series. A triaxial fills the strain columns, a suction path (swcc) the
// suction columns; the wet columns are zero when dry.
struct SeriesRecord {
  std::int64_t step = 0;
  double axial_strain = 0, volumetric_strain = 0;
  double p_pa = 0, q_pa = 0;
  double porosity = 0, coordination = 0;
  double sigma_axial_pa = 0, sigma_lateral_pa = 0;  // lateral: mean of x and y
  double p_cont_pa = 0, q_cont_pa = 0;
  double saturation = 0;
  std::int64_t menisci = 0;
  double p_cap_pa = 0, q_cap_pa = 0, p_chi_pa = 0, p_gamma_pa = 0, p_cap_forces_pa = 0;
  double suction_pa = 0, overlapping_menisci_fraction = 0;
  double time_s = 0;      // simulated time (triaxial)
  double unbalanced = 0;  // unbalanced-force ratio at the record
  std::int64_t pairs_without_bridge = 0;  // wet: see WetSummary
};

struct RunResult {
  std::string kind;  // isotropic, triaxial, swcc
  RunSummary summary;
  std::vector<SeriesRecord> series;
  bool cancelled = false;
  // Non-empty when the run ended but did not succeed (a servo did not converge): why, in one line.
  // The summary and the series are still what was measured.
  std::string failure;
  // A triaxial run with a SampleCache: "cached" or "fresh" and the sample's key (TriaxialResult).
  // Not part of the summary: the result is the same either way.
  std::string prepared_sample, prepared_sample_key;
  // The final state of the sample, and the bridge table its wet law points into.
  std::shared_ptr<const dem::Scene> scene;
  std::shared_ptr<const tables::BridgeTable> bridge_table;
};

}  // namespace pendular::experiments
