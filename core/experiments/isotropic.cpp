#include "experiments/isotropic.h"
#include "experiments/validate.h"

#if PENDULAR_EXPERIMENTS_WET
#include "wet/scene_state.h"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "dem/loose_cloud.h"
#include "dem/measurements.h"
#include "experiments/stress_servo.h"

namespace pendular::experiments {

double effective_compaction_friction_deg(const IsotropicSpec& spec) noexcept {
  if (const auto preset = preset_compaction_friction_deg(spec.preset)) return *preset;
  return spec.compaction_friction_deg.value_or(0.0);
}

double preparation_friction_deg(const IsotropicSpec& spec) noexcept {
  return spec.sample.as_prepared ? spec.material.friction_deg : effective_compaction_friction_deg(spec);
}

void validate(const IsotropicSpec& spec) {
  if (auto e = check(spec)) throw_field_error(*e);
}

double compaction_max_rate_per_s(const IsotropicSpec& spec) {
  const double d50 = median_diameter_m(spec.sample);
  return spec.max_inertial_number / (d50 * std::sqrt(spec.material.density_kg_m3 / spec.pressure_pa));
}

HoldResult hold_isotropic(dem::Scene& scene, double pressure_pa, double max_rate_per_s, double tolerance,
                          double unbalanced_threshold, std::int64_t max_steps, std::int64_t check_interval,
                          std::string_view phase, Observer& observer) {
  ServoSettings ss;
  ss.integral_gain = 0.0;  // static target: proportional only
  ss.max_strain_rate_per_s = max_rate_per_s;
  StressServo servo({true, true, true}, Eigen::Vector3d::Constant(pressure_pa), ss);
  HoldResult r;
  const double v0 = scene.cell().volume_m3();
  double ub0 = -1;  // unbalanced force ratio at the first check
  for (std::int64_t k = 1; k <= max_steps; ++k) {
    scene.step(dem::Measure::normal_stresses);  // the servo and the checks read the diagonal only
    servo.update(scene);
    r.steps = k;
    if (k % check_interval != 0) continue;
    const Eigen::Matrix3d s = dem::total_stress_pa(scene);
    const double p = dem::mean_stress_pa(s);
    bool ok = std::abs(p - pressure_pa) <= tolerance * pressure_pa;
    for (int a = 0; a < 3; ++a) ok = ok && std::abs(s(a, a) - pressure_pa) <= 2 * tolerance * pressure_pa;
    ok = ok && dem::unbalanced_force_ratio(scene) <= unbalanced_threshold;
    Progress pr;
    pr.phase = phase;
    pr.step = k;
    pr.strain = 1.0 - scene.cell().volume_m3() / v0;
    pr.p_pa = p;
    pr.q_pa = s(2, 2) - 0.5 * (s(0, 0) + s(1, 1));
    // Half for the stress reaching its target, half for the unbalanced force falling to its
    // threshold (on a log scale from the first check): p arrives early, the settling takes the time.
    const double ub = dem::unbalanced_force_ratio(scene);
    if (ub0 < 0) ub0 = std::max(ub, unbalanced_threshold * 1.0001);
    const double settled = ub <= unbalanced_threshold ? 1.0
                           : std::clamp(std::log(ub0 / ub) / std::log(ub0 / unbalanced_threshold), 0.0, 1.0);
    pr.fraction = 0.5 * std::clamp(p / pressure_pa, 0.0, 1.0) + 0.5 * settled;
    pr.eta_s = -1.0;  // convergence time of a servo is not predictable from progress so far
    observer.on_progress(pr);
    observer.on_record(scene, {phase, pr.strain, false, ok});
    if (ok) {
      r.converged = true;
      break;
    }
    if (observer.cancel_requested()) {
      r.cancelled = true;
      break;
    }
  }
  scene.cell().set_velocity_gradient(Eigen::Matrix3d::Zero());
  return r;
}

WetSummary wet_summary([[maybe_unused]] const dem::Scene& scene) {
  WetSummary w;
#if PENDULAR_EXPERIMENTS_WET
  const auto& cap = scene.settings().capillary;
  if (!cap || cap->mode == capillary::MeniscusMode::dry) return w;
  const wet::WetSceneState st = wet::measure_wet(scene);
  w.wet = true;
  w.menisci = st.menisci;
  w.pairs_without_bridge = st.pairs_without_bridge;
  w.saturation = st.saturation;
  w.overlapping_menisci_fraction = st.overlapping_menisci_fraction;
  w.p_cap_pa = st.stress.p_cap_pa;
  w.q_cap_pa = st.stress.q_cap_pa;
  w.p_chi_pa = st.stress.p_chi_pa;
  w.p_gamma_pa = st.stress.p_gamma_pa;
  w.p_cap_forces_pa = st.stress.p_cap_forces_pa;
#endif
  return w;
}

IsotropicResult run_isotropic(const IsotropicSpec& spec, Observer& observer) {
  validate(spec);
  const auto t0 = std::chrono::steady_clock::now();
  dem::Packing pk = starting_packing(spec.sample, spec.material);
  IsotropicResult res;
  dem::SceneSettings set = paper_scene_settings(spec.material, spec.sample, preparation_friction_deg(spec), spec.threads);
  if (spec.fluid.enabled) {
    const auto [lo, hi] = std::minmax_element(pk.particles.radius.begin(), pk.particles.radius.end());
    res.bridge_table = build_fluid_table(spec.fluid, *lo, *hi, spec.threads);
    set.capillary = capillary_params(spec.fluid, res.bridge_table);
  }
  res.scene = std::make_unique<dem::Scene>(std::move(pk.particles), pk.cell, set);
  dem::Scene& scene = *res.scene;
  const double v0 = scene.cell().volume_m3();
  // As prepared: the packing is taken as it is (validate() checked its stress at rest).
  const HoldResult h = spec.sample.as_prepared
                           ? HoldResult{0, true, false}
                           : hold_isotropic(scene, spec.pressure_pa, compaction_max_rate_per_s(spec),
                                            spec.stress_tolerance, spec.unbalanced_threshold, spec.max_steps,
                                            spec.check_interval, "compaction", observer);
  res.converged = h.converged;
  res.cancelled = h.cancelled;
  res.steps = h.steps;
  scene.step(true);  // a measuring step at rest (cell velocity gradient is zero now)
  res.steps += 1;
  res.stress_pa = dem::total_stress_pa(scene);
  res.p_pa = dem::mean_stress_pa(res.stress_pa);
  res.porosity = dem::porosity(scene);
  res.coordination = dem::coordination_number(scene);
  res.unbalanced = dem::unbalanced_force_ratio(scene);
  res.timestep_s = scene.timestep_s();
  res.critical_timestep_s = scene.critical_timestep_s();
  res.wet = wet_summary(scene);
  observer.on_record(scene, {"prepared", 1.0 - scene.cell().volume_m3() / v0, true, true});
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pendular::experiments
