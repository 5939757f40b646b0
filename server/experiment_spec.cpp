#include "experiment_spec.h"

#include "wet/meniscus_mode.h"
#include "format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {


// Range check that also rejects NaN and infinities.
std::optional<SpecError> range(const std::string& field, double v, double lo, double hi, bool lo_open = false,
                               const std::string& unit = "") {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (ok) return std::nullopt;
  return SpecError{false, field,
                   field + " must be in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]" +
                       (unit.empty() ? "" : " " + unit) + ", got " + format_number(v)};
}

}  // namespace

v1::ExperimentSpec with_defaults(v1::ExperimentSpec s) {
  auto* sc = s.mutable_scene();
  if (sc->particles() == 0) sc->set_particles(2000);
  if (sc->seed() == 0) sc->set_seed(1);
  auto* m = sc->mutable_material();
  if (m->young_pa() == 0) m->set_young_pa(50e6);
  if (m->stiffness_ratio() == 0) m->set_stiffness_ratio(0.5);
  // Presence, not zero, means "given": 0 friction and 0 damping are valid choices.
  if (!m->has_friction_deg()) m->set_friction_deg(30);
  if (m->density_kg_m3() == 0) m->set_density_kg_m3(2650);
  if (!m->has_local_damping()) m->set_local_damping(0.2);
  auto* f = s.mutable_fluid();
  if (f->menisci().empty()) f->set_menisci("dry");
  if (f->gamma_n_per_m() == 0) f->set_gamma_n_per_m(0.073);
  auto* p = s.mutable_preparation();
  if (!p->has_compaction_friction_deg()) p->set_compaction_friction_deg(30);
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
  if (s.outputs().record_strain_interval() == 0) s.mutable_outputs()->set_record_strain_interval(0.001);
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
  const auto& sc = s.scene();
  if (sc.particles() < 50) return range("scene.particles", sc.particles(), 50, limits.max_particles);
  if (sc.particles() > limits.max_particles)
    return SpecError{true, "scene.particles",
                     "scene.particles " + std::to_string(sc.particles()) + " exceeds this daemon's limit of " +
                         std::to_string(limits.max_particles) + " (pendulard --max-particles)"};
  double last_d = 0, last_f = -1;
  for (int i = 0; i < sc.psd().curve_size(); ++i) {
    const auto& pt = sc.psd().curve(i);
    const std::string f = "scene.psd.curve[" + std::to_string(i) + "]";
    if (auto e = range(f + ".diameter_m", pt.diameter_m(), 1e-7, 1e-1, true, "m")) return e;
    if (auto e = range(f + ".passing_fraction", pt.passing_fraction(), 0, 1)) return e;
    if (pt.diameter_m() <= last_d || pt.passing_fraction() < last_f)
      return SpecError{false, f, f + " must increase in diameter_m and not decrease in passing_fraction"};
    last_d = pt.diameter_m();
    last_f = pt.passing_fraction();
  }
  if (sc.psd().curve_size() == 1) return SpecError{false, "scene.psd.curve", "scene.psd.curve needs at least 2 points"};
  const auto& m = sc.material();
  if (auto e = range("scene.material.young_pa", m.young_pa(), 1e3, 1e12, true, "Pa")) return e;
  if (auto e = range("scene.material.stiffness_ratio", m.stiffness_ratio(), 0, 10, true)) return e;
  if (auto e = range("scene.material.friction_deg", m.friction_deg(), 0, 89, false, "deg")) return e;
  if (auto e = range("scene.material.density_kg_m3", m.density_kg_m3(), 1, 1e5, true, "kg/m^3")) return e;
  if (auto e = range("scene.material.local_damping", m.local_damping(), 0, 0.99)) return e;
  const auto& f = s.fluid();
  if (!wet::parse_meniscus_mode(f.menisci()))
    return SpecError{false, "fluid.menisci",
                     "fluid.menisci must be one of dry, contacts_only, contacts_then_stretched, all_admissible, got '" +
                         f.menisci() + "'"};
  // A suction path takes its suctions from swcc.suctions_pa, not fluid.suction_pa.
  if (f.menisci() != "dry" && !(f.suction_pa() > 0) && s.protocol_case() != v1::ExperimentSpec::kSwcc)
    return SpecError{false, "fluid.suction_pa",
                     "fluid.suction_pa must be > 0 Pa with fluid.menisci " + f.menisci() + ", got " +
                         format_number(f.suction_pa())};
  if (auto e = range("fluid.theta_deg", f.theta_deg(), 0, 90)) return e;
  if (f.theta_deg() >= 90) return SpecError{false, "fluid.theta_deg", "fluid.theta_deg must be in [0, 90) deg"};
  if (auto e = range("fluid.suction_pa", f.suction_pa(), 0, 1e8, false, "Pa")) return e;
  if (auto e = range("fluid.gamma_n_per_m", f.gamma_n_per_m(), 0, 10, true, "N/m")) return e;
  const auto& p = s.preparation();
  if (auto e = range("preparation.pressure_pa", p.pressure_pa(), 0, 1e7, false, "Pa")) return e;
  if (auto e = range("preparation.compaction_friction_deg", p.compaction_friction_deg(), 0, 89, false, "deg")) return e;
  if (auto e = range("preparation.stress_tolerance", p.stress_tolerance(), 1e-4, 0.2)) return e;
  if (auto e = range("preparation.unbalanced_threshold", p.unbalanced_threshold(), 1e-5, 0.5)) return e;
  switch (s.protocol_case()) {
    case v1::ExperimentSpec::kIsotropic:
      if (auto e = range("isotropic.pressure_pa", s.isotropic().pressure_pa(), 100, 1e7, false, "Pa")) return e;
      break;
    case v1::ExperimentSpec::kTriaxial: {
      const auto& t = s.triaxial();
      if (auto e = range("triaxial.confining_pa", t.confining_pa(), 100, 1e7, false, "Pa")) return e;
      if (auto e = range("triaxial.max_axial_strain", t.max_axial_strain(), 0, 0.5, true)) return e;
      if (auto e = range("triaxial.inertial_number", t.inertial_number(), 1e-6, 1e-1)) return e;
      if (!experiments::parse_wetting(t.wetting()))
        return SpecError{false, "triaxial.wetting",
                         "triaxial.wetting must be during_compaction or before_loading, got '" + t.wetting() + "'"};
      if (auto e = range("outputs.record_strain_interval", s.outputs().record_strain_interval(), 1e-5, 0.1, true))
        return e;
      const double rows = t.max_axial_strain() / s.outputs().record_strain_interval();
      if (rows > limits.max_series_rows)
        return SpecError{true, "outputs.record_strain_interval",
                         "triaxial.max_axial_strain / outputs.record_strain_interval = " + format_number(rows) +
                             " rows exceeds this daemon's result limit of " + std::to_string(limits.max_series_rows) +
                             " rows (pendulard --max-series-rows)"};
      break;
    }
    case v1::ExperimentSpec::kSwcc: {
      const auto& w = s.swcc();
      if (w.suctions_pa_size() == 0)
        return SpecError{false, "swcc.suctions_pa", "swcc.suctions_pa must hold 1 to 64 distinct suctions, got none"};
      if (w.suctions_pa_size() > limits.max_series_rows)
        return SpecError{true, "swcc.suctions_pa",
                         "swcc.suctions_pa holds " + std::to_string(w.suctions_pa_size()) +
                             " suctions, over this daemon's result limit of " + std::to_string(limits.max_series_rows) +
                             " rows (pendulard --max-series-rows)"};
      for (int i = 0; i < w.suctions_pa_size(); ++i)
        if (auto e = range("swcc.suctions_pa[" + std::to_string(i) + "]", w.suctions_pa(i), 0, 1e8, true, "Pa"))
          return e;
      std::vector<double> distinct(w.suctions_pa().begin(), w.suctions_pa().end());
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      if (distinct.size() > 64)
        return SpecError{false, "swcc.suctions_pa",
                         "swcc.suctions_pa must hold at most 64 distinct suctions (one bridge table), got " +
                             std::to_string(distinct.size())};
      if (auto e = range("swcc.pressure_pa", w.pressure_pa(), 100, 1e7, false, "Pa")) return e;
      if (f.menisci() == "dry")
        return SpecError{false, "fluid.menisci",
                         "fluid.menisci must be contacts_only (pseudo-wetting), all_admissible (pseudo-drying) or "
                         "contacts_then_stretched for swcc, got 'dry'"};
      break;
    }
    case v1::ExperimentSpec::PROTOCOL_NOT_SET:
      return SpecError{false, "protocol", "protocol must be one of isotropic, triaxial, swcc"};
  }
  if (auto e = range("threads", s.threads(), 1, 64)) return e;
  return std::nullopt;
}

experiments::IsotropicSpec to_isotropic(const v1::ExperimentSpec& s) {
  experiments::IsotropicSpec out;
  out.sample.particles = static_cast<std::size_t>(s.scene().particles());
  out.sample.seed = s.scene().seed();
  for (const auto& pt : s.scene().psd().curve()) out.sample.psd_curve.push_back({pt.diameter_m(), pt.passing_fraction()});
  const auto& m = s.scene().material();
  out.material.young_pa = m.young_pa();
  out.material.stiffness_ratio = m.stiffness_ratio();
  out.material.friction_deg = m.friction_deg();
  out.material.density_kg_m3 = m.density_kg_m3();
  out.material.local_damping = m.local_damping();
  out.compaction_friction_deg = s.preparation().compaction_friction_deg();
  out.stress_tolerance = s.preparation().stress_tolerance();
  out.unbalanced_threshold = s.preparation().unbalanced_threshold();
  const auto& f = s.fluid();
  out.fluid.enabled = f.menisci() != "dry";
  out.fluid.suction_pa = f.suction_pa();
  out.fluid.contact_angle_deg = f.theta_deg();
  out.fluid.surface_tension_n_per_m = f.gamma_n_per_m();
  out.fluid.menisci = wet::parse_meniscus_mode(f.menisci()).value_or(wet::kDefaultMeniscusMode);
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
  out.fluid.enabled = true;
  out.fluid.suction_pa = 0;  // unused: the path's suctions
  out.preparation.fluid = experiments::FluidSpec{};  // the sample is prepared dry
  out.suctions_pa.assign(s.swcc().suctions_pa().begin(), s.swcc().suctions_pa().end());
  out.pressure_pa = s.swcc().pressure_pa();
  out.preparation.pressure_pa = out.pressure_pa;
  out.threads = s.threads();
  return out;
}

}  // namespace pendular::server
