#include "experiment_spec.h"

#include "experiments/fluid_choice.h"
#include "experiments/validate.h"
#include "format.h"
#include "spec_packing.h"
#include "vtk_output.h"
#include "capillary/meniscus_mode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {

constexpr double kDefaultRecordStrainInterval = 0.001;

// Core's field paths (experiments/validate.h) as paths of ExperimentSpec's JSON mapping, longest
// prefix first. "preparation.pressure_pa" is the protocol's own pressure (handled below).
constexpr std::pair<const char*, const char*> kFieldNames[] = {
    {"sample.psd_curve", "scene.psd.curve"},
    {"sample.as_prepared", "scene.packing.as_prepared"},
    {"sample.", "scene."},
    {"material.", "scene.material."},
    {"fluid.contact_angle_deg", "fluid.theta_deg"},
    {"fluid.surface_tension_n_per_m", "fluid.gamma_n_per_m"},
    {"triaxial.record_strain_interval", "outputs.record_strain_interval"},
};

std::string proto_field(const std::string& core, const v1::ExperimentSpec& s) {
  if (core == "preparation.pressure_pa") {
    if (s.has_triaxial()) return "triaxial.confining_pa";
    if (s.has_swcc()) return "swcc.pressure_pa";
    return "isotropic.pressure_pa";
  }
  if (core == "preparation.fluid") return "fluid";
  for (const auto& [from, to] : kFieldNames) {
    const std::string f = from;
    if (core.rfind(f, 0) != 0) continue;
    std::string out = to + core.substr(f.size());
    const auto k = out.find(".mass_fraction_passing");
    if (k != std::string::npos) out.replace(k, 22, ".passing_fraction");
    return out;
  }
  return core;
}

SpecError from_core(const experiments::FieldError& core, const v1::ExperimentSpec& s) {
  experiments::FieldError e = experiments::renamed(core, proto_field(core.field, s));
  // The proto's int32 can hold what core's count cannot: say what was sent.
  if (core.field == "sample.particles") {
    e.got = std::to_string(s.scene().particles());
    e = experiments::renamed(e, e.field);
  }
  return SpecError{false, e.field, e.range, e.got, e.message};
}

SpecError limit(std::string field, std::string range, std::string got, std::string message) {
  return SpecError{true, std::move(field), std::move(range), std::move(got), std::move(message)};
}

SpecError invalid(std::string field, std::string range, std::string got, std::string why) {
  std::string m = field + " must be " + range + ", got " + got + (why.empty() ? "" : " (" + why + ")");
  return SpecError{false, std::move(field), std::move(range), std::move(got), std::move(m)};
}

// The daemon's resource limits: policy of this daemon, not domains (RESOURCE_EXHAUSTED). Sizes
// first (they bound the cost of validating the rest).
std::optional<SpecError> check_size_limits(const v1::ExperimentSpec& s, const ExperimentLimits& limits) {
  const int n = s.scene().particles();
  if (n > limits.max_particles)
    return limit("scene.particles", "<= " + std::to_string(limits.max_particles), std::to_string(n),
                 "scene.particles " + std::to_string(n) + " exceeds this daemon's limit of " +
                     std::to_string(limits.max_particles) + " (pendulard --max-particles)");
  if (s.threads() > limits.max_threads)
    return limit("threads", "<= " + std::to_string(limits.max_threads), std::to_string(s.threads()),
                 "threads " + std::to_string(s.threads()) + " exceeds this daemon's limit of " +
                     std::to_string(limits.max_threads) + " threads per job");
  return std::nullopt;
}

// Rows a job would record: checked once core has accepted the values they come from.
std::optional<SpecError> check_row_limits(const v1::ExperimentSpec& s, const ExperimentLimits& limits) {
  if (s.has_triaxial()) {
    const double rows = s.triaxial().max_axial_strain() / s.outputs().record_strain_interval();
    if (rows > limits.max_series_rows)
      return limit("outputs.record_strain_interval", "<= " + std::to_string(limits.max_series_rows) + " rows",
                   format_number(rows) + " rows",
                   "triaxial.max_axial_strain / outputs.record_strain_interval = " + format_number(rows) +
                       " rows exceeds this daemon's result limit of " + std::to_string(limits.max_series_rows) +
                       " rows (pendulard --max-series-rows)");
  }
  if (s.has_swcc() && s.swcc().suctions_pa_size() > limits.max_series_rows)
    return limit("swcc.suctions_pa", "<= " + std::to_string(limits.max_series_rows) + " rows",
                 std::to_string(s.swcc().suctions_pa_size()),
                 "swcc.suctions_pa holds " + std::to_string(s.swcc().suctions_pa_size()) +
                     " suctions, over this daemon's result limit of " + std::to_string(limits.max_series_rows) +
                     " rows (pendulard --max-series-rows)");
  return std::nullopt;
}

// The request's liquid as core's choice sees it: a suction path (swcc.suctions_pa) is a suction.
experiments::MeniscusChoice choose_meniscus_mode(const v1::ExperimentSpec& s) {
  experiments::FluidRequest r;
  if (!s.fluid().menisci().empty()) r.menisci = capillary::parse_meniscus_mode(s.fluid().menisci());
  r.suction_pa = s.fluid().suction_pa();
  if (s.has_swcc() && r.suction_pa == 0 && s.swcc().suctions_pa_size() > 0) r.suction_pa = s.swcc().suctions_pa(0);
  // A NaN angle is the angle's own error (core names its range), not a question of mode.
  if (s.fluid().has_theta_deg() && std::isfinite(s.fluid().theta_deg())) r.theta_deg = s.fluid().theta_deg();
  const bool path = s.has_swcc() && s.fluid().suction_pa() == 0;
  return experiments::choose_meniscus_mode(
      r, {"fluid.menisci", path ? "swcc.suctions_pa" : "fluid.suction_pa", "fluid.theta_deg"});
}

}  // namespace

v1::ExperimentSpec with_defaults(v1::ExperimentSpec s) {
  auto* sc = s.mutable_scene();
  if (sc->particles() == 0 && !sc->has_packing()) sc->set_particles(2000);  // a packing: its own count
  if (sc->seed() == 0) sc->set_seed(1);
  auto* m = sc->mutable_material();
  if (m->young_pa() == 0) m->set_young_pa(50e6);
  if (m->stiffness_ratio() == 0) m->set_stiffness_ratio(0.5);
  // Presence, not zero, means "given": 0 friction and 0 damping are valid choices.
  if (!m->has_friction_deg()) m->set_friction_deg(30);
  if (m->density_kg_m3() == 0) m->set_density_kg_m3(2650);
  if (!m->has_local_damping()) m->set_local_damping(0.2);
  if (m->contact_law().empty()) m->set_contact_law("linear");
  if (!m->has_poisson_ratio()) m->set_poisson_ratio(0.25);
  if (!m->has_rolling_stiffness_ratio()) m->set_rolling_stiffness_ratio(0.5);
  if (!m->has_rolling_damping_ratio()) m->set_rolling_damping_ratio(0.3);
  auto* f = s.mutable_fluid();
  // Core decides (experiments/fluid_choice.h): a suction, a theta or a suction path is wet, with the
  // paper's contacts_then_stretched unless a mode is named. A dry mode named with them stays, for
  // validate() to refuse.
  if (f->menisci().empty()) f->set_menisci(capillary::to_string(choose_meniscus_mode(s).mode));
  if (f->gamma_n_per_m() == 0) f->set_gamma_n_per_m(0.073);
  auto* p = s.mutable_preparation();
  // The preset, and the compaction friction it fixes (core's one mapping, experiments/preparation.h):
  // a friction given alone is preset custom; an unknown name is left for validate() to refuse.
  if (p->preset().empty())
    p->set_preset(experiments::to_string(p->has_compaction_friction_deg() ? experiments::Preparation::custom
                                                                          : experiments::kDefaultPreparation));
  if (const auto preset = experiments::parse_preparation(p->preset()); preset && !p->has_compaction_friction_deg())
    if (const auto friction = experiments::preset_compaction_friction_deg(*preset))
      p->set_compaction_friction_deg(*friction);
  if (p->stress_tolerance() == 0) p->set_stress_tolerance(0.01);
  if (p->unbalanced_threshold() == 0) p->set_unbalanced_threshold(0.01);
  switch (s.protocol_case()) {
    case v1::ExperimentSpec::kIsotropic:
      if (s.isotropic().pressure_pa() == 0) s.mutable_isotropic()->set_pressure_pa(10e3);
      break;
    case v1::ExperimentSpec::kTriaxial: {
      auto* t = s.mutable_triaxial();
      if (t->confining_pa() == 0) t->set_confining_pa(20e3);
      if (t->max_axial_strain() == 0) t->set_max_axial_strain(0.2);
      if (t->inertial_number() == 0) t->set_inertial_number(1e-3);
      if (t->wetting().empty()) t->set_wetting("before_loading");
      break;
    }
    case v1::ExperimentSpec::kSwcc:
      if (s.swcc().pressure_pa() == 0) s.mutable_swcc()->set_pressure_pa(10e3);
      break;
    case v1::ExperimentSpec::PROTOCOL_NOT_SET:
      break;
  }
  if (s.outputs().record_strain_interval() == 0)
    s.mutable_outputs()->set_record_strain_interval(kDefaultRecordStrainInterval);
  if (s.threads() == 0) s.set_threads(1);
  return s;
}

std::string kind_of(const v1::ExperimentSpec& s) {
  switch (s.protocol_case()) {
    case v1::ExperimentSpec::kIsotropic: return "isotropic";
    case v1::ExperimentSpec::kTriaxial: return "triaxial";
    case v1::ExperimentSpec::kSwcc: return "swcc";
    case v1::ExperimentSpec::PROTOCOL_NOT_SET: break;
  }
  return "";
}

std::optional<SpecError> validate(const v1::ExperimentSpec& s, const ExperimentLimits& limits) {
  if (s.protocol_case() == v1::ExperimentSpec::PROTOCOL_NOT_SET)
    return invalid("protocol", "one of isotropic, triaxial, swcc", "none", "");
  if (auto e = check_size_limits(s, limits)) return e;
  if (auto e = experiments::check_meniscus_mode_name(s.fluid().menisci())) return from_core(*e, s);
  if (auto c = choose_meniscus_mode(s); c.error) return from_core(*c.error, s);
  if (auto e = experiments::check_contact_law_name(s.scene().material().contact_law())) return from_core(*e, s);
  if (s.has_triaxial())
    if (auto e = experiments::check_wetting_name(s.triaxial().wetting())) return from_core(*e, s);
  if (auto e = experiments::check_preparation_name(s.preparation().preset())) return from_core(*e, s);
  // preparation.pressure_pa has no meaning of its own: the protocol's pressure is the target.
  const double target = s.has_triaxial() ? s.triaxial().confining_pa()
                        : s.has_swcc()   ? s.swcc().pressure_pa()
                                         : s.isotropic().pressure_pa();
  const double prep = s.preparation().pressure_pa();
  if (prep != 0 && prep != target)
    return invalid("preparation.pressure_pa", "0 or " + proto_field("preparation.pressure_pa", s) + " = " +
                                                  format_number(target) + " Pa",
                   format_number(prep) + " Pa", "the sample is compacted to the protocol's pressure");
  // Only a triaxial records by strain: a value set for another protocol would be ignored.
  if (!s.has_triaxial() && s.outputs().record_strain_interval() != kDefaultRecordStrainInterval)
    return invalid("outputs.record_strain_interval", "unset (" + kind_of(s) + " records no strain series)",
                   format_number(s.outputs().record_strain_interval()), "");
  if (auto e = check_scene_packing(s, limits)) return e;
  std::optional<experiments::FieldError> e;
  switch (s.protocol_case()) {
    case v1::ExperimentSpec::kIsotropic: e = experiments::check(to_isotropic(s)); break;
    case v1::ExperimentSpec::kTriaxial: e = experiments::check(to_triaxial(s)); break;
    case v1::ExperimentSpec::kSwcc: e = experiments::check(to_swcc(s)); break;
    case v1::ExperimentSpec::PROTOCOL_NOT_SET: break;
  }
  if (e) return from_core(*e, s);
  if (auto v = check_vtk_output(s, limits)) return v;
  return check_row_limits(s, limits);
}

experiments::IsotropicSpec to_isotropic(const v1::ExperimentSpec& s) {
  experiments::IsotropicSpec out;
  // A negative count becomes 0, which core rejects (validate() then reports the value sent).
  out.sample.particles = static_cast<std::size_t>(std::max(0, s.scene().particles()));
  out.sample.seed = s.scene().seed();
  if (s.scene().particles_per_chunk() > 0) out.sample.particles_per_chunk = s.scene().particles_per_chunk();
  for (const auto& pt : s.scene().psd().curve()) out.sample.psd_curve.push_back({pt.diameter_m(), pt.passing_fraction()});
  if (s.scene().has_packing()) {  // parsed by check_scene_packing's rules (validate() runs it first)
    out.sample.packing = scene_packing(s);
    if (s.scene().particles() == 0) out.sample.particles = out.sample.packing->particles.size();
    out.sample.as_prepared = s.scene().packing().as_prepared();
  }
  const auto& m = s.scene().material();
  out.material.young_pa = m.young_pa();
  out.material.stiffness_ratio = m.stiffness_ratio();
  out.material.friction_deg = m.friction_deg();
  out.material.density_kg_m3 = m.density_kg_m3();
  out.material.local_damping = m.local_damping();
  // An unknown name is caught by validate(), which runs the same parse first.
  out.material.contact_law = dem::parse_contact_law(m.contact_law()).value_or(dem::ContactLaw::linear);
  out.material.poisson_ratio = m.poisson_ratio();
  out.material.rolling_friction = m.rolling_friction();
  out.material.rolling_stiffness_ratio = m.rolling_stiffness_ratio();
  out.material.rolling_damping_ratio = m.rolling_damping_ratio();
  // An unknown name is refused by validate() first.
  out.preset =
      experiments::parse_preparation(s.preparation().preset()).value_or(experiments::kDefaultPreparation);
  if (s.preparation().has_compaction_friction_deg())
    out.compaction_friction_deg = s.preparation().compaction_friction_deg();
  out.stress_tolerance = s.preparation().stress_tolerance();
  out.unbalanced_threshold = s.preparation().unbalanced_threshold();
  const auto& f = s.fluid();
  out.fluid.enabled = f.menisci() != "dry";
  out.fluid.suction_pa = f.suction_pa();
  out.fluid.contact_angle_deg = f.theta_deg();
  out.fluid.surface_tension_n_per_m = f.gamma_n_per_m();
  // An unknown name is refused by validate() before any run; the fallback only keeps this total.
  out.fluid.menisci = capillary::parse_meniscus_mode(f.menisci()).value_or(capillary::kDefaultMeniscusMode);
  out.pressure_pa = s.has_isotropic() ? s.isotropic().pressure_pa()
                                      : (s.preparation().pressure_pa() > 0 ? s.preparation().pressure_pa() : 10e3);
  out.threads = s.threads();
  return out;
}

experiments::TriaxialSpec to_triaxial(const v1::ExperimentSpec& s) {
  experiments::TriaxialSpec out;
  out.preparation = to_isotropic(s);
  out.confining_pa = s.triaxial().confining_pa();
  out.max_axial_strain = s.triaxial().max_axial_strain();
  out.inertial_number = s.triaxial().inertial_number();
  out.record_strain_interval = s.outputs().record_strain_interval();
  out.threads = s.threads();
  out.fluid = out.preparation.fluid;
  out.wetting = experiments::parse_wetting(s.triaxial().wetting()).value_or(experiments::Wetting::before_loading);
  if (out.wetting == experiments::Wetting::before_loading) out.preparation.fluid = experiments::FluidSpec{};
  return out;
}

experiments::SwccSpec to_swcc(const v1::ExperimentSpec& s) {
  experiments::SwccSpec out;
  out.preparation = to_isotropic(s);
  out.fluid = out.preparation.fluid;
  out.fluid.enabled = true;  // a dry mode stays dry here, and core refuses it for a path
  out.preparation.fluid = experiments::FluidSpec{};  // the sample is prepared dry
  out.suctions_pa.assign(s.swcc().suctions_pa().begin(), s.swcc().suctions_pa().end());
  out.pressure_pa = s.swcc().pressure_pa();
  out.preparation.pressure_pa = out.pressure_pa;
  out.threads = s.threads();
  return out;
}

}  // namespace pendular::server
