#include "experiments/runner.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pendular::experiments {

namespace {

template <class Record>
void copy_wet(SeriesRecord& row, const Record& rec) {
  row.saturation = rec.saturation;
  row.menisci = static_cast<std::int64_t>(rec.menisci);
  row.p_cap_pa = rec.p_cap_pa;
  row.q_cap_pa = rec.q_cap_pa;
  row.p_chi_pa = rec.p_chi_pa;
  row.p_gamma_pa = rec.p_gamma_pa;
  row.p_cap_forces_pa = rec.p_cap_forces_pa;
  row.pairs_without_bridge = static_cast<std::int64_t>(rec.pairs_without_bridge);
}

double rate(std::int64_t steps, std::int64_t particles, double wall_s) {
  return wall_s > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / wall_s : 0;
}

// Shortest text that reads back as the same number (for messages).
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  for (int p = 1; p <= 17; ++p) {
    char s[32];
    std::snprintf(s, sizeof s, "%.*g", p, v);
    if (std::strtod(s, nullptr) == v) return s;
  }
  return buf;
}

}  // namespace

const char* kind_of(const ExperimentSpec& spec) {
  struct Name {
    const char* operator()(const IsotropicSpec&) const { return "isotropic"; }
    const char* operator()(const TriaxialSpec&) const { return "triaxial"; }
    const char* operator()(const SwccSpec&) const { return "swcc"; }
  };
  return std::visit(Name{}, spec);
}

std::optional<FieldError> check(const ExperimentSpec& spec) {
  return std::visit([](const auto& s) { return check(s); }, spec);
}

void set_table_provider(ExperimentSpec& spec, const TableProvider& provider) {
  struct Set {
    const TableProvider& p;
    void operator()(IsotropicSpec& s) const { s.fluid.table_provider = p; }
    void operator()(TriaxialSpec& s) const {
      s.fluid.table_provider = p;
      s.preparation.fluid.table_provider = p;
    }
    void operator()(SwccSpec& s) const {
      s.fluid.table_provider = p;
      s.preparation.fluid.table_provider = p;
    }
  };
  std::visit(Set{provider}, spec);
}

RunResult to_run_result(IsotropicResult&& r, const IsotropicSpec& spec) {
  RunResult out;
  out.kind = "isotropic";
  out.cancelled = r.cancelled;
  RunSummary& s = out.summary;
  s.particles = static_cast<std::int64_t>(spec.sample.particles);
  s.porosity = r.porosity;
  s.porosity_initial = r.porosity;
  s.p_pa = r.p_pa;
  s.coordination = r.coordination;
  s.contacts_per_particle = r.coordination;
  s.saturation = r.wet.saturation;
  s.pairs_without_bridge = static_cast<std::int64_t>(r.wet.pairs_without_bridge);
  s.steps = r.steps;
  s.preparation_steps = r.steps;
  s.wall_s = r.wall_s;
  s.particle_steps_per_s = rate(r.steps, s.particles, r.wall_s);
  s.timestep_s = r.timestep_s;
  s.critical_timestep_s = r.critical_timestep_s;
  s.unbalanced = r.unbalanced;
  s.converged = r.converged;
  s.completed = !r.cancelled;
  if (!r.converged && !r.cancelled) out.failure = "isotropic compaction did not converge";
  out.bridge_table = r.bridge_table;
  out.scene = std::move(r.scene);
  return out;
}

RunResult to_run_result(TriaxialResult&& r, const TriaxialSpec& spec) {
  RunResult out;
  out.kind = "triaxial";
  out.cancelled = r.cancelled;
  RunSummary& s = out.summary;
  const auto& t = r.summary;
  s.particles = static_cast<std::int64_t>(spec.preparation.sample.particles);
  s.porosity_initial = r.porosity_initial;
  s.peak_q_pa = t.peak_q_pa;
  s.peak_p_pa = t.peak_p_pa;
  s.phi_peak_deg = t.phi_peak_deg;
  s.residual_q_pa = t.residual_q_pa;
  s.steps = r.steps;
  s.wall_s = r.wall_s;
  s.particle_steps_per_s = r.particle_steps_per_s;
  s.contacts_per_particle = r.contacts_per_particle;
  s.porosity = r.preparation.porosity;
  s.p_pa = r.preparation.p_pa;
  s.coordination = r.contacts_per_particle;
  s.saturation = r.wet_initial.saturation;  // at the start of loading, as in Table 2
  s.pairs_without_bridge = static_cast<std::int64_t>(r.wet_initial.pairs_without_bridge);
  s.eta_cont_peak = t.eta_cont_peak;
  s.p_cont_at_peak_pa = t.p_cont_at_peak_pa;
  s.q_cont_at_peak_pa = t.q_cont_at_peak_pa;
  s.strain_at_peak = t.strain_at_peak;
  s.residual_p_pa = t.residual_p_pa;
  s.phi_residual_deg = t.phi_residual_deg;
  s.max_lateral_error = t.max_lateral_error;
  s.axial_strain_rate_per_s = r.axial_strain_rate_per_s;
  s.inertial_number = r.inertial_number;
  s.timestep_s = r.timestep_s;
  s.critical_timestep_s = r.preparation.critical_timestep_s;
  s.preparation_steps = r.preparation.steps + r.stabilisation_steps;
  s.loading_steps = r.loading_steps;
  s.unbalanced = r.records.empty() ? r.preparation.unbalanced : r.records.back().unbalanced;
  s.converged = r.preparation.converged;
  s.completed = r.completed;
  for (const auto& rec : r.records) {
    SeriesRecord row;
    row.step = rec.step;
    row.time_s = rec.time_s;
    row.axial_strain = rec.axial_strain;
    row.volumetric_strain = rec.volumetric_strain;
    row.p_pa = rec.p_pa;
    row.q_pa = rec.q_pa;
    row.porosity = rec.porosity;
    row.coordination = rec.coordination;
    row.sigma_axial_pa = rec.sigma_axial_pa;
    row.sigma_lateral_pa = 0.5 * (rec.sigma_lateral_x_pa + rec.sigma_lateral_y_pa);
    row.p_cont_pa = rec.p_cont_pa;
    row.q_cont_pa = rec.q_cont_pa;
    row.unbalanced = rec.unbalanced;
    copy_wet(row, rec);
    row.suction_pa = spec.fluid.enabled ? spec.fluid.suction_pa : 0.0;  // constant-suction test
    out.series.push_back(row);
  }
  out.prepared_sample = r.prepared_sample;
  out.prepared_sample_key = r.prepared_sample_key;
  out.bridge_table = r.preparation.bridge_table;
  out.scene = std::move(r.preparation.scene);
  return out;
}

RunResult to_run_result(SwccResult&& r, const SwccSpec& spec) {
  RunResult out;
  out.kind = "swcc";
  out.cancelled = r.cancelled;
  RunSummary& s = out.summary;
  s.particles = static_cast<std::int64_t>(spec.preparation.sample.particles);
  s.porosity_initial = r.preparation.porosity;  // the dry prepared sample
  s.contacts_per_particle = r.preparation.coordination;
  if (!r.records.empty()) {  // the state at the path's last suction
    const auto& last = r.records.back();
    s.porosity = last.porosity;
    s.p_pa = last.p_pa;
    s.coordination = last.coordination;
    s.saturation = last.saturation;
    s.unbalanced = last.unbalanced;
    s.pairs_without_bridge = static_cast<std::int64_t>(last.pairs_without_bridge);
  }
  s.steps = r.steps;
  s.preparation_steps = r.preparation.steps;
  s.wall_s = r.wall_s;
  s.particle_steps_per_s = rate(r.steps, s.particles, r.wall_s);
  s.timestep_s = r.preparation.timestep_s;
  s.critical_timestep_s = r.preparation.critical_timestep_s;
  s.converged = r.converged;
  s.completed = r.completed;
  std::int64_t step = r.preparation.steps;
  std::string unconverged;
  for (const auto& rec : r.records) {
    step += rec.steps;
    SeriesRecord row;
    row.step = step;
    row.suction_pa = rec.suction_pa;
    copy_wet(row, rec);
    row.porosity = rec.porosity;
    row.coordination = rec.coordination;
    row.p_pa = rec.p_pa;
    row.q_pa = rec.q_pa;
    row.overlapping_menisci_fraction = rec.overlapping_menisci_fraction;
    row.unbalanced = rec.unbalanced;
    out.series.push_back(row);
    if (!rec.converged) unconverged += (unconverged.empty() ? "" : ", ") + number(rec.suction_pa) + " Pa";
  }
  if (!r.cancelled && !r.preparation.converged)
    out.failure = "swcc: the dry compaction did not converge";
  else if (!r.cancelled && !unconverged.empty())
    out.failure = "swcc: the stress servo did not converge at suction " + unconverged;
  out.bridge_table = r.preparation.bridge_table;
  out.scene = std::move(r.preparation.scene);
  return out;
}

RunResult run_experiment(const ExperimentSpec& spec, Observer& observer, SampleCache* cache) {
  struct Run {
    Observer& obs;
    SampleCache* cache;
    RunResult operator()(const IsotropicSpec& s) const { return to_run_result(run_isotropic(s, obs), s); }
    RunResult operator()(const TriaxialSpec& s) const { return to_run_result(run_triaxial(s, obs, cache), s); }
    RunResult operator()(const SwccSpec& s) const { return to_run_result(run_swcc(s, obs), s); }
  };
  return std::visit(Run{observer, cache}, spec);
}

}  // namespace pendular::experiments
