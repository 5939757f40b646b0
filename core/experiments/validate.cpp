#include "experiments/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

#include "dem/loose_cloud.h"
#include "dem/measurements.h"
#include "dem/pair_list.h"
#if PENDULAR_EXPERIMENTS_WET
#include "bridge/validate.h"
#include "tables/spec.h"
#endif

namespace pendular::experiments {
namespace {

using Err = std::optional<FieldError>;

// Limits of a path and of a sample's size distribution: what the protocols and the PSD sampler
// were written for (a sampled particle scans the curve's segments, so the curve stays short).
constexpr std::size_t kMaxPathPoints = 1000;
constexpr std::size_t kMaxDistinctSuctions = 64;  // one scene table (tables::validate says the same)
constexpr std::size_t kMaxPsdPoints = 1000;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string given(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string build_message(const FieldError& e) {
  const bool interval = !e.range.empty() && (e.range[0] == '[' || e.range[0] == '(' || e.range[0] == '{');
  std::string m = e.field + (interval ? " must be in " : " must be ") + e.range + ", got " + e.got;
  if (!e.why.empty()) m += " (" + e.why + ")";
  return m;
}

FieldError make(std::string field, std::string range, std::string got, std::string why = "") {
  FieldError e{std::move(field), std::move(range), std::move(got), std::move(why), ""};
  e.message = build_message(e);
  return e;
}

std::string interval(double lo, double hi, bool lo_open, bool hi_open, const char* unit) {
  std::string r = std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  if (unit && *unit) r += std::string(" ") + unit;
  return r;
}

// NaN and infinities never pass.
Err in(const std::string& field, double v, double lo, double hi, const char* unit = "", bool lo_open = false,
       bool hi_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (ok) return std::nullopt;
  return make(field, interval(lo, hi, lo_open, hi_open, unit), given(v));
}

Err in_int(const std::string& field, long long v, long long lo, long long hi) {
  if (v >= lo && v <= hi) return std::nullopt;
  // Appended, not operator+: GCC 12 flags that form with a false -Wrestrict.
  std::string range = "[";
  range.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
  return make(field, range, std::to_string(v));
}

const char* kWetModes = "{contacts_only, contacts_then_stretched, all_admissible}";

// The range part of a core/tables message "<field> must be in [0, 85], got 88" ("[0, 85]").
std::string range_of(const std::string& message) {
  auto a = message.find("must be ");
  if (a == std::string::npos) return message;
  a += 8;
  if (message.compare(a, 3, "in ") == 0) a += 3;
  const auto b = message.find(", got", a);
  return message.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

#if PENDULAR_EXPERIMENTS_WET
// The largest suction the table builder accepts for this scene (its u* bound, found by bisection
// on tables::validate itself so that the bound stays written once, there); 0 if none.
double max_table_suction(tables::TableSpec ts, double rejected) {
  auto accepted = [&](double u) {
    ts.suctions_pa = {u};
    const auto e = tables::validate(ts);
    return !e || e->field != "suctions_pa";
  };
  double lo = rejected;
  for (int k = 0; k < 40 && !accepted(lo); ++k) lo /= 10;
  if (!accepted(lo)) return 0;
  double hi = rejected;
  for (int k = 0; k < 100; ++k) {
    const double mid = std::sqrt(lo * hi);
    (accepted(mid) ? lo : hi) = mid;
  }
  // Printed with 4 digits, rounded down so that the printed bound is itself accepted.
  const double p = std::pow(10.0, std::floor(std::log10(lo)) - 3);
  return std::floor(lo / p) * p;
}

// The scene's bridge table over the size distribution's radii (the sample's lie inside them).
// `suction_field(i)` names suction i of `suctions`.
template <class Name>
Err check_table(const FluidSpec& f, const std::vector<double>& suctions, const SampleSpec& sample, Name suction_field) {
  const auto [rmin, rmax] = sample_radius_range_m(sample);
  const tables::TableSpec ts = fluid_table_spec(f, suctions, rmin, rmax);
  const auto e = tables::validate(ts);
  if (!e) return std::nullopt;
  const std::string owner = "the scene's bridge table: " + e->message;
  if (e->field == "theta_deg")
    return make("fluid.contact_angle_deg", range_of(e->message) + " deg", given(f.contact_angle_deg));
  if (e->field == "gamma_n_per_m")
    return make("fluid.surface_tension_n_per_m", range_of(e->message) + " N/m", given(f.surface_tension_n_per_m));
  if (e->field == "rel_accuracy") return make("fluid.table_accuracy", range_of(e->message), given(f.table_accuracy));
  if ((e->field == "rmin_m" || e->field == "rmax_m") && sample.packing)
    return make("sample.packing", "radii the bridge table covers", "rmin " + given(rmin) + " m, rmax " + given(rmax) + " m",
                owner);
  if (e->field == "rmin_m" || e->field == "rmax_m")
    return make("sample.psd_curve", "a grading the bridge table covers", "Dmin " + given(2 * rmin) + " m, Dmax " +
                                                                              given(2 * rmax) + " m", owner);
  if (e->field == "suctions_pa") {
    for (std::size_t i = 0; i < suctions.size(); ++i) {
      tables::TableSpec one = ts;
      one.suctions_pa = {suctions[i]};
      if (const auto ei = tables::validate(one); ei && ei->field == "suctions_pa") {
        const double top = max_table_suction(one, suctions[i]);
        return make(suction_field(i), top > 0 ? "(0, " + num(top) + "] Pa" : "none", given(suctions[i]) + " Pa",
                    "u* = u_c Rmax / gamma at the largest sphere, Rmax = " + num(rmax) + " m, gamma = " +
                        num(f.surface_tension_n_per_m) + " N/m; " + owner);
      }
    }
    return make(suction_field(0), "what " + std::string("the bridge table covers"), "the path", owner);
  }
  return make("fluid", "what the bridge table covers", e->field, owner);
}

#else
template <class Name>
Err check_table(const FluidSpec&, const std::vector<double>&, const SampleSpec&, Name) {
  return make("fluid.menisci", "{dry}", "a liquid", "this build has no core/wet (PENDULAR_CORE_PARTS)");
}
#endif

// The sample's spheres, exactly as make_loose_cloud draws them (same seed, same generator order).
std::vector<double> sample_diameters(const SampleSpec& s) {
  std::mt19937_64 rng(s.seed);
  return make_psd(s).sample_diameters_m(s.particles, rng);
}

// The periodic cell must stay wider than the neighbour list's reach (dem::PairList::list_cutoff of
// two largest spheres, with the scene's default skin), or the list cannot be built. Its edge is at
// least (sum of sphere volumes)^(1/3) (solid fraction <= 1), and an axial strain e shortens it by
// (1 - e). The wet reach is larger still (it depends on the built table): this is the dry bound.
Err check_cell(const SampleSpec& s, double strain) {
  if (s.packing) {
    // The given cell itself; an axial strain shortens its z edge.
    const auto [rmin, rmax] = sample_radius_range_m(s);
    dem::NeighborSettings ns;
    ns.skin_m = 0.4 * rmin;
    const double reach = dem::PairList::list_cutoff(rmax, rmax, ns);
    Eigen::Vector3d w = s.packing->cell.perpendicular_widths_m();
    w.z() *= 1 - strain;
    if (w.minCoeff() >= reach) return std::nullopt;
    return make("sample.packing", "a cell wider than the neighbour reach " + num(reach) + " m",
                "a cell " + num(w.minCoeff()) + " m wide" + (strain > 0 ? " at the final axial strain" : ""),
                "two largest spheres plus skin must fit across the periodic cell");
  }
  const std::vector<double> d = sample_diameters(s);
  double vs = 0, dmin = d.front(), dmax = d.front();
  for (double x : d) {
    vs += std::numbers::pi / 6 * x * x * x;
    dmin = std::min(dmin, x);
    dmax = std::max(dmax, x);
  }
  dem::NeighborSettings ns;
  ns.skin_m = 0.4 * 0.5 * dmin;  // dem::Scene's default skin
  const double reach = dem::PairList::list_cutoff(0.5 * dmax, 0.5 * dmax, ns);
  const double edge = std::cbrt(vs) * (1 - strain);
  if (edge >= reach) return std::nullopt;
  // The edge grows as particles^(1/3) for a given grading; 10 % over the estimate.
  const double need = 1.1 * static_cast<double>(s.particles) * std::pow(reach / edge, 3);
  return make("sample.particles", "[" + std::to_string(static_cast<long long>(std::ceil(need))) + ", 2000000]",
              std::to_string(s.particles),
              "too few for this grading" + std::string(strain > 0 ? " and axial strain" : "") +
                  ": the periodic cell, at most " + num(edge) + " m wide, must stay wider than the neighbour reach " +
                  num(reach) + " m (two largest spheres plus skin); the lower bound is an estimate");
}

// A packing taken as prepared must be at the target stress now: one measuring step at rest with the
// material's contact law. The mean must be within the servo's tolerance, as hold_isotropic accepts
// a state; each axis within 5 times it (hold_isotropic: 2 times), because a file carries no
// tangential springs and their loss moves a few percent of the stress between the axes (2.6 % on
// one axis for a 120-sphere sample saved at convergence).
Err check_as_prepared(const IsotropicSpec& s) {
  dem::Packing pk = starting_packing(s.sample, s.material);
  dem::Scene scene(std::move(pk.particles), pk.cell, paper_scene_settings(s.material, s.sample, preparation_friction_deg(s), 1));
  scene.step(true);
  const Eigen::Matrix3d st = dem::total_stress_pa(scene);
  const double p = dem::mean_stress_pa(st), target = s.pressure_pa, tol = s.stress_tolerance;
  bool ok = std::abs(p - target) <= tol * target;
  for (int a = 0; a < 3; ++a) ok = ok && std::abs(st(a, a) - target) <= 5 * tol * target;
  if (ok) return std::nullopt;
  return make("sample.as_prepared",
              "a packing at the target stress " + num(target) + " Pa (mean within " + num(100 * tol) + " %, each axis within " +
                  num(500 * tol) + " %)",
              "p = " + num(p) + " Pa (" + num(st(0, 0)) + ", " + num(st(1, 1)) + ", " + num(st(2, 2)) + " Pa on x, y, z)",
              "measured at rest with the material's contact law; compact it instead (without as_prepared)");
}

// The preset and the compaction friction: custom needs one in [0, 89] deg; a named preset takes
// none, or its own value (a spec as the daemon ran it states both).
Err check_preparation(const IsotropicSpec& s) {
  const std::optional<double> preset = preset_compaction_friction_deg(s.preset);
  if (!preset) {
    if (!s.compaction_friction_deg)
      return make("preparation.compaction_friction_deg", "[0, 89] deg", "none",
                  "preset custom takes its compaction friction from here; or name a preset: paper, dense, loose");
    return in("preparation.compaction_friction_deg", *s.compaction_friction_deg, 0, 89, "deg");
  }
  if (s.compaction_friction_deg && !(*s.compaction_friction_deg == *preset))
    return make("preparation.compaction_friction_deg", "unset or " + num(*preset) + " deg",
                given(*s.compaction_friction_deg) + " deg",
                std::string("preparation.preset ") + to_string(s.preset) +
                    " fixes it; to choose the compaction friction, set the preset to custom");
  return std::nullopt;
}

Err check_preparation_fields(const IsotropicSpec& s) {
  if (auto e = check(s.sample)) return e;
  if (auto e = check(s.material)) return e;
  if (s.sample.packing && s.sample.packing->file_density_kg_m3 &&
      std::abs(*s.sample.packing->file_density_kg_m3 - s.material.density_kg_m3) >
          1e-9 * s.material.density_kg_m3)
    return make("material.density_kg_m3", num(*s.sample.packing->file_density_kg_m3) + " kg/m^3",
                given(s.material.density_kg_m3) + " kg/m^3", "the packing file gives its atoms that density");
  if (s.sample.as_prepared && s.fluid.enabled)
    return make("sample.as_prepared", "false with a wet preparation", "true",
                "a packing taken as prepared is dry; wet it before loading (triaxial wetting before_loading)");
  if (auto e = in("preparation.pressure_pa", s.pressure_pa, 100, 1e7, "Pa")) return e;
  if (auto e = check_preparation(s)) return e;
  if (auto e = in("preparation.stress_tolerance", s.stress_tolerance, 1e-4, 0.2)) return e;
  if (auto e = in("preparation.unbalanced_threshold", s.unbalanced_threshold, 1e-5, 0.5)) return e;
  if (auto e = in("preparation.max_inertial_number", s.max_inertial_number, 0, 0.1, "", true)) return e;
  if (auto e = in_int("preparation.max_steps", s.max_steps, 1, 1000000000)) return e;
  if (auto e = in_int("preparation.check_interval", s.check_interval, 1, std::max<long long>(1, s.max_steps)))
    return e;
  if (auto e = in_int("threads", s.threads, 1, 256)) return e;
  return check(s.fluid);
}

}  // namespace

FieldError renamed(FieldError e, std::string field) {
  e.field = std::move(field);
  e.message = build_message(e);
  return e;
}

void throw_field_error(const FieldError& e) { throw std::invalid_argument(e.message); }

std::optional<FieldError> check(const SampleSpec& s) {
  // With a packing its own count is checked (below), and named as the packing's.
  if (!s.packing)
    if (auto e = in_int("sample.particles", static_cast<long long>(std::min<std::size_t>(s.particles, 1ULL << 62)), 50,
                        2000000))
      return e;
  if (auto e = in("sample.cloud_solid_fraction", s.cloud_solid_fraction, 0.01, 0.4, "", true, true)) return e;
  if (auto e = in_int("sample.particles_per_chunk",
                      static_cast<long long>(std::min<std::size_t>(s.particles_per_chunk, 1ULL << 62)), 1, 100000000))
    return e;
  if (!dem::cpu_supports(s.simd))
    return make("sample.simd", "lanes this CPU has (automatic, sse2" + std::string(dem::cpu_supports(dem::Simd::avx2) ? ", avx2" : "") +
                                   ")",
                dem::to_string(s.simd));
  if (s.as_prepared && !s.packing)
    return make("sample.as_prepared", "false without a packing", "true", "only a given packing can be taken as prepared");
  if (s.packing) {
    const dem::Packing& pk = *s.packing;
    if (auto e = in_int("sample.packing", static_cast<long long>(pk.particles.size()), 50, 2000000))
      return make("sample.packing", "[50, 2000000] particles", std::to_string(pk.particles.size()) + " particles");
    if (s.particles != pk.particles.size())
      return make("sample.particles", std::to_string(pk.particles.size()), std::to_string(s.particles),
                  "the packing's count");
    if (!s.psd_curve.empty())
      return make("sample.psd_curve", "empty", std::to_string(s.psd_curve.size()) + " points",
                  "the packing's own radii are the grading");
    if (auto why = dem::check_packing(pk, kMaxPackingOverlap))
      return make("sample.packing",
                  "spheres inside the cell, radii > 0, overlaps at most " + num(100 * kMaxPackingOverlap) +
                      " % of the smaller radius",
                  *why);
    return std::nullopt;
  }
  const auto& c = s.psd_curve;
  if (c.empty()) return std::nullopt;  // Table 1
  if (c.size() < 2 || c.size() > kMaxPsdPoints)
    return make("sample.psd_curve", "2 to " + std::to_string(kMaxPsdPoints) + " points", std::to_string(c.size()) +
                                                                                            " points");
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string f = "sample.psd_curve[" + std::to_string(i) + "]";
    const double lo = i == 0 ? 1e-7 : c[i - 1].diameter_m;
    if (auto e = in(f + ".diameter_m", c[i].diameter_m, lo, 0.1, "m", true)) {
      if (i > 0) e = make(e->field, e->range, e->got, "diameters increase along the curve");
      return e;
    }
    const double pass = c[i].mass_fraction_passing;
    if (i == 0 && pass != 0) return make(f + ".mass_fraction_passing", "0", given(pass), "the curve starts at 0 passing");
    if (i + 1 == c.size() && pass != 1)
      return make(f + ".mass_fraction_passing", "1", given(pass), "the curve ends at 1 passing (all of the mass)");
    if (i > 0)
      if (auto e = in(f + ".mass_fraction_passing", pass, c[i - 1].mass_fraction_passing, 1))
        return make(e->field, e->range, e->got, "cumulative: never decreasing");
  }
  return std::nullopt;
}

std::optional<FieldError> check(const MaterialSpec& m) {
  if (auto e = in("material.young_pa", m.young_pa, 1e3, 1e12, "Pa")) return e;
  if (auto e = in("material.stiffness_ratio", m.stiffness_ratio, 0, 1)) return e;
  if (auto e = in("material.friction_deg", m.friction_deg, 0, 89, "deg")) return e;
  if (auto e = in("material.density_kg_m3", m.density_kg_m3, 1, 1e5, "kg/m^3")) return e;
  if (auto e = in("material.local_damping", m.local_damping, 0, 0.99)) return e;
  if (auto e = in("material.timestep_safety", m.timestep_safety, 0.01, 1)) return e;
  if (auto e = in("material.poisson_ratio", m.poisson_ratio, 0, 0.49)) return e;
  if (auto e = in("material.rolling_friction", m.rolling_friction, 0, 1)) return e;
  if (auto e = in("material.rolling_stiffness_ratio", m.rolling_stiffness_ratio, 0.01, 10)) return e;
  if (auto e = in("material.rolling_damping_ratio", m.rolling_damping_ratio, 0, 1)) return e;
  return std::nullopt;
}

std::optional<FieldError> check(const FluidSpec& f) {
#if PENDULAR_EXPERIMENTS_WET
  // Checked dry or wet: a dry test still carries its angle and tension (a campaign's dry jobs are
  // labelled by theta), so neither may be NaN.
  if (auto e = bridge::validate_theta_deg(f.contact_angle_deg))
    return make("fluid.contact_angle_deg", range_of(e->message) + " deg", given(f.contact_angle_deg));
#else
  if (auto e = in("fluid.contact_angle_deg", f.contact_angle_deg, 0, 90, "deg", false, true)) return e;
#endif
  if (!(std::isfinite(f.surface_tension_n_per_m) && f.surface_tension_n_per_m > 0))
    return make("fluid.surface_tension_n_per_m", "(0, inf) N/m", given(f.surface_tension_n_per_m));
  if (!(std::isfinite(f.table_accuracy) && f.table_accuracy > 0))
    return make("fluid.table_accuracy", "(0, inf)", given(f.table_accuracy));
  if (!f.enabled) {
    if (f.suction_pa != 0)
      return make("fluid.suction_pa", "0", given(f.suction_pa) + " Pa",
                  "the fluid is dry (fluid.menisci dry): a suction would be ignored; choose a meniscus mode " +
                      std::string(kWetModes));
    return std::nullopt;
  }
#if !PENDULAR_EXPERIMENTS_WET
  return make("fluid.menisci", "{dry}", to_string(f.menisci), "this build has no core/wet (PENDULAR_CORE_PARTS)");
#else
  if (f.menisci == capillary::MeniscusMode::dry)
    return make("fluid.menisci", kWetModes, "dry", "the fluid is enabled: dry would build a table and run dry");
  return in("fluid.suction_pa", f.suction_pa, 0, 1e8, "Pa", true);
#endif
}

std::optional<FieldError> check(const IsotropicSpec& s) {
  if (auto e = check_preparation_fields(s)) return e;
  if (s.fluid.enabled)
    if (auto e = check_table(s.fluid, {s.fluid.suction_pa}, s.sample, [](std::size_t) { return "fluid.suction_pa"; }))
      return e;
  if (auto e = check_cell(s.sample, 0)) return e;
  if (s.sample.as_prepared) return check_as_prepared(s);
  return std::nullopt;
}

std::optional<FieldError> check(const TriaxialSpec& s) {
  if (auto e = in("triaxial.confining_pa", s.confining_pa, 100, 1e7, "Pa")) return e;
  if (auto e = in("triaxial.max_axial_strain", s.max_axial_strain, 1e-3, 0.5)) return e;
  if (auto e = in("triaxial.inertial_number", s.inertial_number, 1e-6, 0.1)) return e;
  if (auto e = in("triaxial.record_strain_interval", s.record_strain_interval, 1e-5, s.max_axial_strain)) {
    if (s.record_strain_interval > s.max_axial_strain) e->why = "at most triaxial.max_axial_strain";
    e->message = build_message(*e);
    return e;
  }
  if (auto e = in("triaxial.residual_window", s.residual_window, 0, 1, "", true)) return e;
  if (auto e = in_int("threads", s.threads, 1, 256)) return e;
  if (auto e = check(s.fluid)) return e;
  const FluidSpec& pf = s.preparation.fluid;
  if (s.fluid.enabled && pf.enabled) {
    if (s.wetting == Wetting::before_loading)
      return make("preparation.fluid", "disabled", "enabled", "wetting before_loading compacts the sample dry");
    if (pf.suction_pa != s.fluid.suction_pa || pf.contact_angle_deg != s.fluid.contact_angle_deg ||
        pf.surface_tension_n_per_m != s.fluid.surface_tension_n_per_m || pf.menisci != s.fluid.menisci ||
        pf.table_accuracy != s.fluid.table_accuracy)
      return make("preparation.fluid", "disabled or equal to fluid", "a different fluid",
                  "wetting during_compaction runs one liquid through the whole test");
  }
  IsotropicSpec prep = s.preparation;
  prep.pressure_pa = s.confining_pa;
  prep.threads = s.threads;
  if (s.fluid.enabled && s.wetting == Wetting::during_compaction) prep.fluid = s.fluid;
  if (auto e = check_preparation_fields(prep)) return e;
  const FluidSpec& wet = s.fluid.enabled ? s.fluid : prep.fluid;
  if (wet.enabled)
    if (auto e = check_table(wet, {wet.suction_pa}, prep.sample, [](std::size_t) { return "fluid.suction_pa"; }))
      return e;
  if (auto e = check_cell(prep.sample, s.max_axial_strain)) return e;
  if (prep.sample.as_prepared) return check_as_prepared(prep);
  return std::nullopt;
}

std::optional<FieldError> check(const SwccSpec& s) {
  const auto& u = s.suctions_pa;
  if (u.empty() || u.size() > kMaxPathPoints)
    return make("swcc.suctions_pa", "1 to " + std::to_string(kMaxPathPoints) + " path points", std::to_string(u.size()));
  for (std::size_t i = 0; i < u.size(); ++i)
    if (auto e = in("swcc.suctions_pa[" + std::to_string(i) + "]", u[i], 0, 1e8, "Pa", true)) return e;
  std::vector<double> distinct = u;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() > kMaxDistinctSuctions)
    return make("swcc.suctions_pa", "at most " + std::to_string(kMaxDistinctSuctions) + " distinct suctions",
                std::to_string(distinct.size()), "one scene bridge table covers the path");
  if (auto e = in("swcc.pressure_pa", s.pressure_pa, 100, 1e7, "Pa")) return e;
  if (auto e = in_int("threads", s.threads, 1, 256)) return e;
  if (!s.fluid.enabled || s.fluid.menisci == capillary::MeniscusMode::dry)
    return make("fluid.menisci", kWetModes, "dry",
                "a suction path needs a liquid: contacts_only is the pseudo-wetting path, all_admissible the "
                "pseudo-drying one");
  if (s.fluid.suction_pa != 0)
    return make("fluid.suction_pa", "0", given(s.fluid.suction_pa) + " Pa",
                "a suction path takes its suctions from swcc.suctions_pa");
  FluidSpec f = s.fluid;
  f.suction_pa = u.front();  // the fluid's other fields, checked with the path's first suction
  if (auto e = check(f)) return e;
  if (s.preparation.fluid.enabled)
    return make("preparation.fluid", "disabled", "enabled", "a suction path starts from a dry sample");
  IsotropicSpec prep = s.preparation;
  prep.pressure_pa = s.pressure_pa;
  prep.threads = s.threads;
  if (auto e = check_preparation_fields(prep)) return e;
  if (auto e = check_table(f, u, prep.sample, [](std::size_t i) { return "swcc.suctions_pa[" + std::to_string(i) + "]"; }))
    return e;
  if (auto e = check_cell(prep.sample, 0)) return e;
  if (prep.sample.as_prepared) return check_as_prepared(prep);
  return std::nullopt;
}

std::optional<FieldError> check(const VtkOutput& v) {
  if (v.dir.empty()) return make("outputs.vtk_dir", "a directory", "''");
  if (auto e = in("outputs.vtk_every_strain", v.every_strain, 0, 0.5, "", true)) return e;
  return in_int("outputs.vtk_every_steps", v.every_steps, 0, 1000000000);
}

// 'name' quoted, cut at 64 characters (an echoed input stays short). Built with append: GCC 12
// flags the operator+ form with a false -Wrestrict.
std::string quoted_name(std::string_view name) {
  std::string q = "'";
  q.append(name.substr(0, 64));
  q.append(name.size() > 64 ? "...'" : "'");
  return q;
}

std::optional<FieldError> check_meniscus_mode_name(std::string_view name) {
  if (capillary::parse_meniscus_mode(name)) return std::nullopt;
  return make("fluid.menisci", "{dry, contacts_only, contacts_then_stretched, all_admissible}",
              quoted_name(name));
}

std::optional<FieldError> check_contact_law_name(std::string_view name) {
  if (dem::parse_contact_law(name) && name != "peer_linear") return std::nullopt;
  return make("material.contact_law", "{linear, hertz_mindlin}",
              quoted_name(name));
}

std::optional<FieldError> check_preparation_name(std::string_view name) {
  if (parse_preparation(name)) return std::nullopt;
  return make("preparation.preset", "{paper, dense, loose, custom}", quoted_name(name));
}

std::optional<FieldError> check_wetting_name(std::string_view name) {
  if (parse_wetting(name)) return std::nullopt;
  return make("triaxial.wetting", "{before_loading, during_compaction}",
              quoted_name(name));
}

namespace {

// What run_isotropic constructs before its first step; `table_suctions` non-empty: a wet table.
DryRun construct(const IsotropicSpec& s, const FluidSpec* wet, const std::vector<double>& table_suctions) {
  dem::Packing pk = starting_packing(s.sample, s.material);
  DryRun out;
  out.particles = pk.particles.size();
  const auto [lo, hi] = std::minmax_element(pk.particles.radius.begin(), pk.particles.radius.end());
  out.rmin_m = *lo;
  out.rmax_m = *hi;
  if (wet) {
#if PENDULAR_EXPERIMENTS_WET
    tables::TableSpec ts = fluid_table_spec(*wet, table_suctions, out.rmin_m, out.rmax_m);
    if (const auto e = tables::validate(ts))
      throw std::invalid_argument("fluid: bridge table spec: " + e->field + ": " + e->message);
    out.table = std::move(ts);
#else
    throw std::invalid_argument("fluid.enabled: this build has no core/wet (PENDULAR_CORE_PARTS)");
#endif
  }
  const dem::SceneSettings set = paper_scene_settings(s.material, s.sample, preparation_friction_deg(s), s.threads);
  const dem::Scene scene(std::move(pk.particles), pk.cell, set);  // dry: the table is not built here
  out.timestep_s = scene.timestep_s();
  out.pairs = scene.pair_list().pairs.size();
  const double rate = compaction_max_rate_per_s(s);
  if (!(std::isfinite(out.timestep_s) && out.timestep_s > 0) || !(std::isfinite(rate) && rate > 0))
    throw std::runtime_error("dry run: time step " + num(out.timestep_s) + " s, compaction rate " + num(rate) + " /s");
  return out;
}

}  // namespace

DryRun dry_run(const IsotropicSpec& s) {
  if (auto e = check(s)) throw_field_error(*e);
  return construct(s, s.fluid.enabled ? &s.fluid : nullptr, {s.fluid.suction_pa});
}

DryRun dry_run(const TriaxialSpec& s) {
  if (auto e = check(s)) throw_field_error(*e);
  IsotropicSpec prep = s.preparation;
  prep.pressure_pa = s.confining_pa;
  prep.threads = s.threads;
  if (s.fluid.enabled && s.wetting == Wetting::during_compaction) prep.fluid = s.fluid;
  const FluidSpec& wet = s.fluid.enabled ? s.fluid : prep.fluid;
  DryRun out = construct(prep, wet.enabled ? &wet : nullptr, {wet.suction_pa});
  const double rate = s.inertial_number / (median_diameter_m(prep.sample) *
                                           std::sqrt(prep.material.density_kg_m3 / s.confining_pa));
  if (!(std::isfinite(rate) && rate > 0)) throw std::runtime_error("dry run: axial strain rate " + num(rate) + " /s");
  return out;
}

DryRun dry_run(const SwccSpec& s) {
  if (auto e = check(s)) throw_field_error(*e);
  IsotropicSpec prep = s.preparation;
  prep.pressure_pa = s.pressure_pa;
  prep.threads = s.threads;
  return construct(prep, &s.fluid, s.suctions_pa);
}

}  // namespace pendular::experiments
