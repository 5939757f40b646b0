#include "experiments/triaxial.h"
#include "experiments/validate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem/measurements.h"
#include "experiments/prepared_sample.h"
#include "experiments/stress_servo.h"

namespace pendular::experiments {

namespace {
double phi_deg(double s1, double s3) {
  if (s1 + s3 <= 0.0) return 0.0;
  return std::asin(std::clamp((s1 - s3) / (s1 + s3), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}
}  // namespace

const char* to_string(Wetting w) noexcept {
  return w == Wetting::before_loading ? "before_loading" : "during_compaction";
}

std::optional<Wetting> parse_wetting(std::string_view text) noexcept {
  if (text == "during_compaction") return Wetting::during_compaction;
  if (text == "before_loading") return Wetting::before_loading;
  return std::nullopt;
}

void validate(const TriaxialSpec& spec) {
  if (auto e = check(spec)) throw_field_error(*e);
}

TriaxialSummary summarise(const std::vector<TriaxialRecord>& records, double confining_pa, double residual_window) {
  TriaxialSummary s;
  if (records.empty()) return s;
  const TriaxialRecord* peak = &records.front();
  for (const auto& r : records) {
    if (r.q_pa > peak->q_pa) peak = &r;
    s.max_lateral_error = std::max({s.max_lateral_error, std::abs(r.sigma_lateral_x_pa - confining_pa) / confining_pa,
                                    std::abs(r.sigma_lateral_y_pa - confining_pa) / confining_pa});
  }
  s.peak_q_pa = peak->q_pa;
  s.peak_p_pa = peak->p_pa;
  s.strain_at_peak = peak->axial_strain;
  s.phi_peak_deg = phi_deg(peak->sigma_axial_pa, 0.5 * (peak->sigma_lateral_x_pa + peak->sigma_lateral_y_pa));
  const double end = records.back().axial_strain;
  double q = 0, p = 0, s1 = 0, s3 = 0;
  int n = 0;
  for (const auto& r : records) {
    if (r.axial_strain >= end * (1.0 - residual_window)) {
      q += r.q_pa;
      p += r.p_pa;
      s1 += r.sigma_axial_pa;
      s3 += 0.5 * (r.sigma_lateral_x_pa + r.sigma_lateral_y_pa);
      ++n;
    }
  }
  s.residual_q_pa = q / n;
  s.residual_p_pa = p / n;
  s.phi_residual_deg = phi_deg(s1 / n, s3 / n);
  for (const auto& r : records) {
    if (r.p_cont_pa <= 0) continue;
    const double eta = r.q_cont_pa / r.p_cont_pa;
    if (eta > s.eta_cont_peak) {
      s.eta_cont_peak = eta;
      s.p_cont_at_peak_pa = r.p_cont_pa;
      s.q_cont_at_peak_pa = r.q_cont_pa;
      s.strain_at_cont_peak = r.axial_strain;
    }
  }
  return s;
}

TriaxialResult load_triaxial(dem::Scene& scene, const TriaxialSpec& spec, Observer& observer) {
  TriaxialResult res;
  const auto t0 = std::chrono::steady_clock::now();
  const double rho = spec.preparation.material.density_kg_m3;
  const double d50 = median_diameter_m(spec.preparation.sample);
  const double rate = spec.inertial_number / (d50 * std::sqrt(rho / spec.confining_pa));
  res.axial_strain_rate_per_s = rate;
  res.inertial_number = spec.inertial_number;
  res.timestep_s = scene.timestep_s();

  // Lateral servo may need to expand about as fast as the axial compression (dilatancy); allow 3x.
  ServoSettings ss;
  ss.max_strain_rate_per_s = 3.0 * rate;
  StressServo servo({true, true, false}, Eigen::Vector3d::Constant(spec.confining_pa), ss);
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  l(2, 2) = -rate;
  scene.cell().set_velocity_gradient(l);

  const double hzz0 = scene.cell().h()(2, 2), v0 = scene.cell().volume_m3();
  res.porosity_initial = dem::porosity(scene);
  res.wet_initial = wet_summary(scene);
  scene.step(true);
  res.contacts_per_particle = dem::coordination_number(scene);
  std::int64_t steps = 1;
  double next_record = 0.0;
  Eigen::Matrix3d acc = Eigen::Matrix3d::Zero(), acc_cont = Eigen::Matrix3d::Zero();
  std::int64_t acc_n = 0;
  double unb_acc = 0.0;
  const double total_steps_est = spec.max_axial_strain / (rate * scene.timestep_s());
  for (;;) {
    servo.update(scene);
    const double ea = 1.0 - scene.cell().h()(2, 2) / hzz0;
    acc += dem::total_stress_pa(scene);
    acc_cont += dem::stress_pa(scene, dem::ForceType::kContact);
    unb_acc += dem::unbalanced_force_ratio(scene);
    ++acc_n;
    const bool done = ea >= spec.max_axial_strain;
    if (ea >= next_record || done) {
      const Eigen::Matrix3d s = acc / static_cast<double>(acc_n);
      TriaxialRecord r;
      r.step = steps;
      r.time_s = scene.time_s();
      r.axial_strain = ea;
      r.volumetric_strain = 1.0 - scene.cell().volume_m3() / v0;
      r.sigma_axial_pa = s(2, 2);
      r.sigma_lateral_x_pa = s(0, 0);
      r.sigma_lateral_y_pa = s(1, 1);
      r.p_pa = s.trace() / 3.0;
      r.q_pa = s(2, 2) - 0.5 * (s(0, 0) + s(1, 1));
      r.porosity = dem::porosity(scene);
      r.coordination = dem::coordination_number(scene);
      r.unbalanced = unb_acc / static_cast<double>(acc_n);
      const Eigen::Matrix3d sc = acc_cont / static_cast<double>(acc_n);
      r.p_cont_pa = sc.trace() / 3.0;
      r.q_cont_pa = sc(2, 2) - 0.5 * (sc(0, 0) + sc(1, 1));
      const WetSummary w = wet_summary(scene);  // cost O(menisci), at record steps only
      assign_wet(r, w);
      res.records.push_back(r);
      acc.setZero();
      acc_cont.setZero();
      acc_n = 0;
      unb_acc = 0.0;
      next_record += spec.record_strain_interval;

      Progress pr;
      pr.phase = "loading";
      pr.step = steps;
      pr.strain = ea;
      pr.p_pa = r.p_pa;
      pr.q_pa = r.q_pa;
      pr.fraction = std::min(1.0, ea / spec.max_axial_strain);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      pr.eta_s = pr.fraction > 0 ? wall * (1.0 - pr.fraction) / pr.fraction : -1.0;
      observer.on_progress(pr);
      observer.on_record(scene, {"loading", ea, false, done});
      if (observer.cancel_requested()) {
        res.cancelled = true;
        break;
      }
    }
    if (done) {
      res.completed = true;
      break;
    }
    if (static_cast<double>(steps) > 4.0 * total_steps_est + 1000.0) break;  // strain rate collapsed: should never happen
    scene.step(dem::Measure::normal_stresses);  // the servo and the records read the diagonal only
    ++steps;
  }
  scene.cell().set_velocity_gradient(Eigen::Matrix3d::Zero());
  res.loading_steps = steps;
  res.steps = steps;
  res.summary = summarise(res.records, spec.confining_pa, spec.residual_window);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.particle_steps_per_s = static_cast<double>(scene.particles().size()) * static_cast<double>(steps) / res.wall_s;
  return res;
}

namespace {

// The test's sample before any liquid of a before_loading test: compacted, then re-balanced at the
// loading friction. What a SampleCache keeps.
struct Prepared {
  IsotropicResult prep;
  std::int64_t stabilisation_steps = 0;
  bool cancelled = false;
};

// Servo the prepared sample back to sigma3 (prep.pressure_pa) after a change of its law.
HoldResult rebalance(dem::Scene& scene, const IsotropicSpec& prep, const char* phase, Observer& observer) {
  return hold_isotropic(scene, prep.pressure_pa, compaction_max_rate_per_s(prep), prep.stress_tolerance,
                        prep.unbalanced_threshold, prep.max_steps, prep.check_interval, phase, observer);
}

Prepared prepare(const TriaxialSpec& spec, const IsotropicSpec& prep, Observer& observer) {
  Prepared p;
  p.prep = run_isotropic(prep, observer);
  p.cancelled = p.prep.cancelled;
  const double loading_friction = spec.preparation.material.friction_deg;
  if (p.cancelled || loading_friction == preparation_friction_deg(prep)) return p;
  // New friction, same stress: let the servo re-balance before loading.
  dem::Scene& scene = *p.prep.scene;
  scene.settings().params.friction_coefficient = std::tan(loading_friction * std::numbers::pi / 180.0);
  const HoldResult h = rebalance(scene, prep, "stabilisation", observer);
  p.stabilisation_steps = h.steps;
  p.cancelled = h.cancelled;
  return p;
}

PreparedSample to_sample(const Prepared& p) {
  PreparedSample s;
  s.scene = p.prep.scene->state();
  s.converged = p.prep.converged;
  s.porosity = p.prep.porosity;
  s.p_pa = p.prep.p_pa;
  s.coordination = p.prep.coordination;
  s.unbalanced = p.prep.unbalanced;
  s.stress_pa = p.prep.stress_pa;
  s.timestep_s = p.prep.timestep_s;
  s.critical_timestep_s = p.prep.critical_timestep_s;
  s.preparation_steps = p.prep.steps;
  s.stabilisation_steps = p.stabilisation_steps;
  return s;
}

// Throws std::invalid_argument when the stored scene cannot be made (Scene(SceneState)).
Prepared from_sample(PreparedSample&& s, const TriaxialSpec& spec) {
  // Threads and lanes are this run's choice; the bits do not depend on them.
  s.scene.settings.threads = spec.threads;
  s.scene.settings.simd = spec.preparation.sample.simd;
  Prepared p;
  p.prep.scene = std::make_unique<dem::Scene>(std::move(s.scene));
  p.prep.converged = s.converged;
  p.prep.porosity = s.porosity;
  p.prep.p_pa = s.p_pa;
  p.prep.coordination = s.coordination;
  p.prep.unbalanced = s.unbalanced;
  p.prep.stress_pa = s.stress_pa;
  p.prep.timestep_s = s.timestep_s;
  p.prep.critical_timestep_s = s.critical_timestep_s;
  p.prep.steps = s.preparation_steps;
  p.stabilisation_steps = s.stabilisation_steps;
  return p;
}

// The stored sample when the cache holds a sound one; nullopt (the cache told why) otherwise.
std::optional<Prepared> cached(const TriaxialSpec& spec, const PreparedSampleKey& key, SampleCache& cache) {
  std::optional<std::vector<std::uint8_t>> bytes = cache.find(key.hex);
  if (!bytes) return std::nullopt;
  std::string why;
  std::optional<PreparedSample> s = decode_prepared_sample(*bytes, key, &why);
  if (s) {
    try {
      return from_sample(std::move(*s), spec);
    } catch (const std::invalid_argument& e) {
      why = e.what();
    }
  }
  cache.on_damaged(key.hex, why);
  return std::nullopt;
}

// With a cache: the stored sample, else a fresh one offered to the cache (unless cancelled).
Prepared prepare_with(SampleCache& cache, const PreparedSampleKey& key, const TriaxialSpec& spec,
                      const IsotropicSpec& prep, Observer& observer, TriaxialResult& res) {
  res.prepared_sample_key = key.hex;
  if (std::optional<Prepared> hit = cached(spec, key, cache)) {
    res.prepared_sample = "cached";
    cache.on_used(key.hex);
    Progress pr;
    pr.phase = "cached sample";
    pr.fraction = 1.0;
    pr.p_pa = hit->prep.p_pa;
    observer.on_progress(pr);
    return std::move(*hit);
  }
  res.prepared_sample = "fresh";
  Prepared p = prepare(spec, prep, observer);
  if (!p.cancelled) cache.put(key.hex, encode_prepared_sample(to_sample(p), key));
  return p;
}

}  // namespace

IsotropicSpec preparation_spec(const TriaxialSpec& spec) {
  IsotropicSpec prep = spec.preparation;
  prep.pressure_pa = spec.confining_pa;
  prep.threads = spec.threads;
  // during_compaction: the wet law for the whole protocol; before_loading: dry until loading.
  if (spec.fluid.enabled && spec.wetting == Wetting::during_compaction) prep.fluid = spec.fluid;
  return prep;
}

TriaxialResult run_triaxial(const TriaxialSpec& spec, Observer& observer, SampleCache* cache) {
  validate(spec);
  const auto t0 = std::chrono::steady_clock::now();
  const IsotropicSpec prep = preparation_spec(spec);
  const bool wet_before_loading = spec.fluid.enabled && spec.wetting == Wetting::before_loading;
  TriaxialResult res;
  const std::optional<PreparedSampleKey> key = cache ? prepared_sample_key(spec) : std::nullopt;
  Prepared p = key ? prepare_with(*cache, *key, spec, prep, observer, res) : prepare(spec, prep, observer);
  const auto cancelled = [&] {
    TriaxialResult out;
    out.cancelled = true;
    out.preparation = std::move(p.prep);
    out.prepared_sample = res.prepared_sample;
    out.prepared_sample_key = res.prepared_sample_key;
    return out;
  };
  if (p.cancelled) return cancelled();
  IsotropicResult& pr = p.prep;
  dem::Scene& scene = *pr.scene;
  std::int64_t stab = p.stabilisation_steps;
  if (wet_before_loading) {
    // Menisci form at the contacts of the prepared (dry) sample; the capillary attraction then
    // contracts it until the total stress is back at sigma3.
    const auto [lo, hi] = std::minmax_element(scene.particles().radius.begin(), scene.particles().radius.end());
    pr.bridge_table = build_fluid_table(spec.fluid, *lo, *hi, spec.threads);
    scene.set_capillary(capillary_params(spec.fluid, pr.bridge_table));
    const HoldResult h = rebalance(scene, prep, "wetting", observer);
    stab += h.steps;
    if (h.cancelled) return cancelled();
  }
  const std::string source = res.prepared_sample, key_hex = res.prepared_sample_key;
  res = load_triaxial(scene, spec, observer);
  res.prepared_sample = source;
  res.prepared_sample_key = key_hex;
  res.stabilisation_steps = stab;
  res.steps = pr.steps + stab + res.loading_steps;
  res.preparation = std::move(pr);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.particle_steps_per_s =
      static_cast<double>(spec.preparation.sample.particles) * static_cast<double>(res.steps) / res.wall_s;
  return res;
}

}  // namespace pendular::experiments
