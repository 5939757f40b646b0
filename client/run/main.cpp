// pendular-run: runs one experiment in-process and prints its result as JSON on stdout, in the
// layout `pendular results -o json` uses for a daemon's job (experiments/result_io.h).
//   pendular-run job --spec spec.json --result result.pb [--progress FILE] [--job-id ID] [--out DIR]
//     the spec file of a daemon's job (protobuf JSON of pendular.v1.ExperimentSpec), as the Slurm
//     executor runs it; the result file is what the daemon ingests
//   pendular-run triaxial --particles N --confining 20kPa --max-strain 0.2 --seed S [--threads T] [--out DIR]
//   pendular-run isotropic --particles N --pressure 10kPa --seed S [--save FILE]
//   wet: add --suction 20kPa [--theta 20] [--gamma 0.073] [--menisci contacts_then_stretched]
//   pendular-run swcc --theta DEG --pressure 10kPa --suctions 1kPa,2kPa,... --menisci MODE [--gamma 0.073]
//                     --particles N --seed S [--threads T] [--out DIR] [--table]
//     {"kind", "summary", "series"} on stdout (--table: the rows as an aligned table), swcc.csv in DIR
//   pendular-run bench --packing FILE --steps K [--threads T] [--law peer|paper]
// Bad input: exit code 2 and one line on stderr naming the field and its allowed range.
#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "units.h"
#include "dir_sample_cache.h"

#include "dem/packing_io.h"
#include "experiments/bench_run.h"
#include "experiments/result_io.h"
#include "experiments/runner.h"
#include "experiments/isotropic.h"
#include "experiments/preparation.h"
#include "experiments/swcc.h"
#include "experiments/triaxial.h"
#include "experiments/fluid_choice.h"
#include "experiments/validate.h"
#ifdef PENDULAR_RUN_JOBS
#include "job_command.h"
#endif
#include "experiments/vtk_recorder.h"

namespace ex = pendular::experiments;

namespace {

// Progress to stderr at most every two seconds.
class StderrProgress final : public ex::Observer {
 public:
  void on_progress(const ex::Progress& p) override {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    std::fprintf(stderr, "[%.*s] step %lld  strain %.4f  p %.1f Pa  q %.1f Pa", static_cast<int>(p.phase.size()),
                 p.phase.data(), static_cast<long long>(p.step), p.strain, p.p_pa, p.q_pa);
    if (p.eta_s >= 0) std::fprintf(stderr, "  eta %.0f s", p.eta_s);
    std::fprintf(stderr, "\n");
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

struct Common {
  std::size_t particles = 2000;
  std::uint64_t seed = 1;
  int threads = 1;
  // The sample preset (experiments/preparation.h), or a custom compaction friction instead.
  std::string preparation = ex::to_string(ex::kDefaultPreparation);
  std::optional<double> compaction_friction_deg;
  double friction_deg = 30.0;
  // Wet (capillary bridges): a --suction or a --theta asks for it (experiments/fluid_choice.h).
  std::string suction;
  std::optional<double> theta_deg;
  std::string gamma;  // with unit; empty: 0.073 N/m
  std::string menisci;  // empty: not named (wet: contacts_then_stretched, the paper's)
  double table_accuracy = 1e-4;
  double timestep_safety = 0.5;
  // A given packing (xyzr or LAMMPS data) instead of the loose cloud.
  std::string packing;
  bool as_prepared = false;
  // Size distribution: 0 = Table 1 (D50 = 0.058 mm, Dmax/Dmin = 3); else linear by mass with the
  // same D50 and this Dmax/Dmin.
  double dmax_over_dmin = 0.0;
  // The contact law (dem/law/): linear (the paper's) or hertz_mindlin; rolling resistance.
  std::string contact_law = "linear";
  std::string young;  // with unit; empty: Table 1's 50 MPa
  double poisson_ratio = 0.25;
  double rolling_friction = 0.0;
  double rolling_stiffness_ratio = 0.5;
  double rolling_damping_ratio = 0.3;
};

// --contact-law, --young, --poisson-ratio and the rolling resistance's three parameters.
void add_law(CLI::App* c, Common& o) {
  c->add_option("--contact-law", o.contact_law,
                "linear (the paper's: kn = 2 Y R1 R2 / (R1 + R2), ks = P kn) or hertz_mindlin (Y is the spheres' E)")
      ->check(CLI::IsMember({"linear", "hertz_mindlin"}))
      ->capture_default_str();
  c->add_option("--young", o.young,
                "the contact law's Y with unit (Pa, kPa, MPa, GPa), e.g. 50MPa (default: Table 1, 50MPa)");
  c->add_option("--poisson-ratio", o.poisson_ratio, "the spheres' Poisson ratio (hertz_mindlin)")->capture_default_str();
  c->add_option("--rolling-friction", o.rolling_friction,
                "rolling resistance mu_r: the rolling moment is capped at mu_r R* fn (0: none)")
      ->capture_default_str();
  c->add_option("--rolling-stiffness-ratio", o.rolling_stiffness_ratio, "rolling spring k_r / kn")->capture_default_str();
  c->add_option("--rolling-damping-ratio", o.rolling_damping_ratio,
                "rolling dashpot, as a fraction of its critical damping")
      ->capture_default_str();
}

// --packing FILE [--as-prepared], exclusive with the cloud's --particles and --seed.
void add_packing(CLI::App* c, Common& o, CLI::Option* particles, CLI::Option* seed) {
  CLI::Option* p = c->add_option("--packing", o.packing,
                                 "start from this packing instead of a loose cloud: xyzr ('# cell Lx Ly Lz', then x y z r "
                                 "in m, as --save writes) or a LAMMPS data file (atom_style sphere)")
                       ->check(CLI::ExistingFile);
  p->excludes(particles);
  p->excludes(seed);
  c->add_flag("--as-prepared", o.as_prepared,
              "with --packing: no compaction; the packing must already be at the protocol's stress")
      ->needs(p);
}

// --preparation paper|dense|loose, or --compaction-friction instead (a custom preparation).
void add_preparation(CLI::App* c, Common& o) {
  CLI::Option* p = c->add_option("--preparation", o.preparation,
                                 "the sample: paper (calibrated so that the dry sample reaches the paper's friction "
                                 "angle, 30.1 deg), dense (frictionless compaction) or loose (compaction at 30 deg); "
                                 "docs/calibration.md")
                       ->check(CLI::IsMember({"paper", "dense", "loose"}))
                       ->capture_default_str();
  c->add_option("--compaction-friction", o.compaction_friction_deg,
                "instead of --preparation: the contact friction angle during compaction, deg")
      ->excludes(p);
}

void add_common(CLI::App* c, Common& o) {
  CLI::Option* particles = c->add_option("--particles", o.particles, "number of spheres");
  CLI::Option* seed = c->add_option("--seed", o.seed, "RNG seed of the loose cloud (same seed, same sample)");
  add_packing(c, o, particles, seed);
  c->add_option("--threads", o.threads, "OpenMP threads");
  add_preparation(c, o);
  c->add_option("--friction", o.friction_deg, "contact friction angle during loading, deg");
  add_law(c, o);
  c->add_option("--suction", o.suction, "matric suction with unit (Pa, kPa, MPa), e.g. 20kPa: a wet test");
  c->add_option("--theta", o.theta_deg, "liquid contact angle, deg (a wet test: needs --suction)");
  c->add_option("--gamma", o.gamma, "surface tension with unit (N/m, mN/m), e.g. 0.073N/m (wet; default 0.073 N/m)");
  c->add_option("--menisci", o.menisci,
                "meniscus mode: contacts_then_stretched (the paper's; default with --suction or --theta), "
                "contacts_only, all_admissible, or dry (default without them; refused with them)")
      ->check(CLI::IsMember({"dry", "contacts_only", "contacts_then_stretched", "all_admissible"}));
  c->add_option("--table-accuracy", o.table_accuracy, "relative accuracy of the scene bridge table (wet)")
      ->capture_default_str();
  c->add_option("--timestep-safety", o.timestep_safety, "time step as a fraction of the critical step")
      ->capture_default_str();
  c->add_option("--dmax-over-dmin", o.dmax_over_dmin,
                "grading Dmax/Dmin in [1, 20], linear by mass with D50 = 0.058 mm (default: Table 1, 3)");
}

// The size distribution --dmax-over-dmin asks for (empty: Table 1).
std::vector<pendular::dem::PsdPoint> psd_curve(double dmax_over_dmin) {
  if (dmax_over_dmin == 0.0) return {};
  if (!(dmax_over_dmin >= 1.0 && dmax_over_dmin <= 20.0))
    throw std::invalid_argument("--dmax-over-dmin must be in [1, 20], got " + std::to_string(dmax_over_dmin));
  return pendular::dem::ParticleSizeDistribution::linear_by_mass(0.058e-3, dmax_over_dmin).curve();
}

// The mode the flags ask for, decided by core (experiments/fluid_choice.h) as for the daemon's specs.
pendular::capillary::MeniscusMode meniscus_mode(const std::string& name, double suction_pa,
                                                std::optional<double> theta_deg) {
  using pendular::capillary::MeniscusMode;  // (header-only here: the dry-only build links no core/wet)
  ex::FluidRequest r;
  if (name == "dry") r.menisci = MeniscusMode::dry;
  if (name == "contacts_only") r.menisci = MeniscusMode::contacts_only;
  if (name == "contacts_then_stretched") r.menisci = MeniscusMode::contacts_then_stretched;
  if (name == "all_admissible") r.menisci = MeniscusMode::all_admissible;
  if (!name.empty() && !r.menisci) throw std::invalid_argument("--menisci: unknown mode " + name);
  r.suction_pa = suction_pa;
  r.theta_deg = theta_deg;
  const ex::MeniscusChoice c = ex::choose_meniscus_mode(r, {"--menisci", "--suction", "--theta"});
  if (c.error) throw std::invalid_argument(c.error->message);
  return c.mode;
}

// --vtk DIR [--vtk-every X]: VTK records of the run (core/experiments/vtk_recorder.h). X is an
// axial strain for triaxial (its loading records), a step count for isotropic and swcc (the
// servo's checks; without it only the states at rest).
struct VtkFlags {
  std::string dir;
  std::string every;
};

void add_vtk(CLI::App* c, VtkFlags& v, const char* every_help) {
  c->add_option("--vtk", v.dir, "write VTK records for ParaView into DIR (particles, contacts, menisci, cell, .pvd)");
  c->add_option("--vtk-every", v.every, every_help)->needs("--vtk");
}

// Core's validator (experiments/validate.h) is the one that decides; its fields are named here by
// the flags that set them. Bad input: one line, exit code 2.
struct BadInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

std::string flag_of(const std::string& field, const char* pressure_flag) {
  static const std::pair<const char*, const char*> names[] = {
      {"sample.particles", "--particles"},
      {"sample.packing", "--packing"},
      {"sample.as_prepared", "--as-prepared"},
      {"material.density_kg_m3", "the material density (pendular-run: 2650 kg/m^3)"},
      {"sample.psd_curve", "the size distribution (Table 1)"},
      {"material.friction_deg", "--friction"},
      {"material.young_pa", "--young"},
      {"material.timestep_safety", "--timestep-safety"},
      {"material.poisson_ratio", "--poisson-ratio"},
      {"material.rolling_friction", "--rolling-friction"},
      {"material.rolling_stiffness_ratio", "--rolling-stiffness-ratio"},
      {"material.rolling_damping_ratio", "--rolling-damping-ratio"},
      {"preparation.preset", "--preparation"},
      {"preparation.compaction_friction_deg", "--compaction-friction"},
      {"fluid.suction_pa", "--suction"},
      {"fluid.contact_angle_deg", "--theta"},
      {"fluid.surface_tension_n_per_m", "--gamma"},
      {"fluid.menisci", "--menisci"},
      {"fluid.table_accuracy", "--table-accuracy"},
      {"triaxial.confining_pa", "--confining"},
      {"triaxial.max_axial_strain", "--max-strain"},
      {"triaxial.inertial_number", "--inertial-number"},
      {"triaxial.wetting", "--wetting"},
      {"swcc.pressure_pa", "--pressure"},
      {"threads", "--threads"},
  };
  if (field == "preparation.pressure_pa") return pressure_flag;
  if (field.rfind("swcc.suctions_pa", 0) == 0) return "--suctions" + field.substr(16);
  for (const auto& [core, flag] : names)
    if (field == core) return flag;
  return field;
}

template <class Spec>
void check_or_exit2(const Spec& spec, const char* pressure_flag) {
  if (auto e = ex::check(spec)) throw BadInput(ex::renamed(*e, flag_of(e->field, pressure_flag)).message);
}

// The recorder for --vtk (nullptr without it); `strain`: --vtk-every is an axial strain, else steps.
std::unique_ptr<ex::VtkRecorder> vtk_recorder(const VtkFlags& v, bool strain, ex::Observer& inner) {
  if (v.dir.empty()) return nullptr;
  ex::VtkOutput out;
  out.dir = v.dir;
  if (!v.every.empty()) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(v.every, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.every.size() || (!strain && x != std::floor(x)))
      throw BadInput("--vtk-every must be " + std::string(strain ? "an axial strain, e.g. 0.01" : "a step count, e.g. 5000") +
                     ", got '" + v.every + "'");
    if (strain) {
      out.every_strain = x;
    } else {
      out.every_steps = static_cast<std::int64_t>(std::clamp(x, -1.0, 2e9));
    }
  }
  if (auto e = ex::check(out)) throw BadInput(ex::renamed(*e, e->field == "outputs.vtk_dir" ? "--vtk" : "--vtk-every").message);
  return std::make_unique<ex::VtkRecorder>(inner, out);
}


double gamma_n_per_m(const Common& o) {
  return o.gamma.empty() ? 0.073 : pendular::units::parse_surface_tension_n_per_m(o.gamma, "--gamma");
}

ex::IsotropicSpec isotropic_spec(const Common& o, double pressure_pa) {
  ex::IsotropicSpec s;
  s.sample.particles = o.particles;
  s.sample.seed = o.seed;
  if (!o.packing.empty()) {
    try {
      s.sample.packing = std::make_shared<const pendular::dem::Packing>(pendular::dem::load_packing(o.packing));
    } catch (const std::runtime_error& e) {
      throw BadInput(std::string("--packing: ") + e.what());
    }
    s.sample.particles = s.sample.packing->particles.size();
    s.sample.as_prepared = o.as_prepared;
  }
  s.sample.psd_curve = psd_curve(o.dmax_over_dmin);
  s.material.friction_deg = o.friction_deg;
  s.material.contact_law = pendular::dem::parse_contact_law(o.contact_law).value_or(pendular::dem::ContactLaw::linear);
  if (!o.young.empty()) s.material.young_pa = pendular::units::parse_modulus_pa(o.young, "--young");
  s.material.poisson_ratio = o.poisson_ratio;
  s.material.rolling_friction = o.rolling_friction;
  s.material.rolling_stiffness_ratio = o.rolling_stiffness_ratio;
  s.material.rolling_damping_ratio = o.rolling_damping_ratio;
  s.material.timestep_safety = o.timestep_safety;
  s.preset = ex::parse_preparation(o.preparation).value_or(ex::kDefaultPreparation);  // checked by CLI11
  if (o.compaction_friction_deg) {
    s.preset = ex::Preparation::custom;
    s.compaction_friction_deg = o.compaction_friction_deg;
  }
  s.pressure_pa = pressure_pa;
  s.threads = o.threads;
  const double suction_pa = o.suction.empty() ? 0.0 : pendular::units::parse_pressure_pa(o.suction, "--suction", 1.0, 1e8);
  const auto mode = meniscus_mode(o.menisci, suction_pa, o.theta_deg);
  if (mode != pendular::capillary::MeniscusMode::dry) {
    s.fluid.enabled = true;  // a --theta without --suction: core refuses the suction of 0
    s.fluid.suction_pa = suction_pa;
    s.fluid.contact_angle_deg = o.theta_deg.value_or(0.0);
    s.fluid.surface_tension_n_per_m = gamma_n_per_m(o);
    s.fluid.menisci = mode;
    s.fluid.table_accuracy = o.table_accuracy;
  }
  return s;
}

// Runs a checked spec through core's one runner and prints its result: `{"kind", "summary"}` on
// stdout (a suction path adds its "series", one row per suction; --table prints those rows as an
// aligned table instead; a run with --vtk adds "vtk_dir" and "vtk_records"); --out DIR also writes
// DIR/result.json and DIR/<kind>.csv, the layout of `pendular results`.
int run_and_print(const ex::ExperimentSpec& spec, const VtkFlags& vf, bool vtk_by_strain, const std::string& out_dir,
                  const std::string& save = "", bool table = false, ex::SampleCache* cache = nullptr) {
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  StderrProgress progress;
  const auto vtk = vtk_recorder(vf, vtk_by_strain, progress);
  ex::Observer& obs = vtk ? static_cast<ex::Observer&>(*vtk) : progress;
  const ex::RunResult r = ex::run_experiment(spec, obs, cache);
  if (!save.empty() && r.scene) pendular::dem::save_packing(save, r.scene->cell(), r.scene->particles());
  std::vector<std::string> files;
  if (!out_dir.empty()) files = ex::write_result_dir(out_dir, r);
  if (table) {
    std::printf("%10s %10s %8s %9s %7s %9s %11s %11s %11s %13s %13s %10s %8s\n", "u_c[kPa]", "S_r[%]", "menisci",
                "porosity", "Z[-]", "p[kPa]", "p_cap[kPa]", "q_cap[kPa]", "p_chi[kPa]", "p_gamma[kPa]", "p_capF[kPa]",
                "overlap[-]", "no_bridge");
    for (const auto& x : r.series)
      std::printf("%10.4g %10.4g %8lld %9.4f %7.3f %9.4f %11.4f %11.4f %11.4f %13.4f %13.4f %10.4f %8lld\n",
                  x.suction_pa / 1e3, 100 * x.saturation, static_cast<long long>(x.menisci), x.porosity,
                  x.coordination, x.p_pa / 1e3, x.p_cap_pa / 1e3, x.q_cap_pa / 1e3, x.p_chi_pa / 1e3,
                  x.p_gamma_pa / 1e3, x.p_cap_forces_pa / 1e3, x.overlapping_menisci_fraction,
                  static_cast<long long>(x.pairs_without_bridge));
  } else {
    ex::ResultExtras extras;
    if (vtk) extras = {true, vtk->dir(), vtk->records().size()};
    std::printf("%s\n", ex::result_json(r, r.kind == "swcc", extras).c_str());
  }
  std::fflush(stdout);
  for (const auto& f : files) std::fprintf(stderr, "wrote %s\n", f.c_str());
  if (vtk) std::fprintf(stderr, "vtk %s (%zu records)\n", vtk->dir().c_str(), vtk->records().size());
  if (!r.failure.empty()) std::fprintf(stderr, "error: %s\n", r.failure.c_str());
  return r.failure.empty() && r.summary.completed ? 0 : 1;
}

int run_isotropic_cmd(const Common& o, const std::string& pressure, const std::string& save, const VtkFlags& vf) {
  const double p = pendular::units::parse_pressure_pa(pressure, "--pressure", 100.0, 10e6);
  const ex::IsotropicSpec spec = isotropic_spec(o, p);
  check_or_exit2(spec, "--pressure");
  return run_and_print(spec, vf, false, "", save);
}

int run_triaxial_cmd(const Common& o, const std::string& confining, double max_strain, double inertial,
                     const std::string& wetting, const std::string& out_dir, const VtkFlags& vf,
                     const std::string& sample_cache) {
  ex::TriaxialSpec spec;
  spec.confining_pa = pendular::units::parse_pressure_pa(confining, "--confining", 100.0, 10e6);
  spec.preparation = isotropic_spec(o, spec.confining_pa);
  spec.wetting = ex::parse_wetting(wetting).value_or(ex::Wetting::before_loading);  // checked by CLI11
  if (spec.preparation.fluid.enabled && spec.wetting == ex::Wetting::before_loading) {
    spec.fluid = spec.preparation.fluid;  // dry preparation, menisci just before loading
    spec.preparation.fluid = ex::FluidSpec{};
  }
  spec.max_axial_strain = max_strain;
  spec.inertial_number = inertial;
  spec.threads = o.threads;
  check_or_exit2(spec, "--confining");
  pendular::run::DirSampleCache cache(sample_cache);
  return run_and_print(spec, vf, true, out_dir, "", false, sample_cache.empty() ? nullptr : &cache);
}

// "1kPa,2kPa,5kPa" -> Pa, in order; each entry named "--suctions[i]" in errors.
std::vector<double> parse_suctions(const std::string& list) {
  std::vector<double> out = pendular::units::parse_pressure_list_pa(list, "--suctions");
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!(out[i] >= 1.0 && out[i] <= 1e8))
      throw std::invalid_argument("--suctions[" + std::to_string(i) + "] must be in [1, 1e8] Pa, got " +
                                  std::to_string(out[i]) + " Pa");
  return out;
}

int run_swcc_cmd(const Common& o, const std::string& pressure, const std::string& suctions, const std::string& out_dir,
                 bool table, const VtkFlags& vf) {
  ex::SwccSpec spec;
  spec.pressure_pa = pendular::units::parse_pressure_pa(pressure, "--pressure", 100.0, 10e6);
  spec.suctions_pa = parse_suctions(suctions);
  spec.preparation = isotropic_spec(o, spec.pressure_pa);
  spec.preparation.fluid = ex::FluidSpec{};  // prepared dry; the liquid comes with the path
  spec.threads = o.threads;
  spec.fluid.enabled = true;
  spec.fluid.contact_angle_deg = o.theta_deg.value_or(0.0);
  spec.fluid.surface_tension_n_per_m = gamma_n_per_m(o);
  // A suction path is wet: contacts_then_stretched unless --menisci names another (dry is refused).
  spec.fluid.menisci = meniscus_mode(o.menisci, spec.suctions_pa.empty() ? 0.0 : spec.suctions_pa.front(), o.theta_deg);
  check_or_exit2(spec, "--pressure");
  return run_and_print(spec, vf, false, out_dir, "", table);
}

int run_bench_cmd(ex::BenchSpec spec, const std::string& law) {
  spec.law = law == "paper"   ? pendular::dem::ContactLaw::linear
             : law == "hertz" ? pendular::dem::ContactLaw::hertz_mindlin
                              : pendular::dem::ContactLaw::peer_linear;
  StderrProgress obs;
  const ex::BenchResult r = ex::run_bench(spec, obs);
  std::printf(
      "{\"particles\": %zu, \"steps\": %lld, \"threads\": %d, \"law\": \"%s\", \"wall_s\": %.4f, "
      "\"particle_steps_per_s\": %.4g, \"contacts_per_particle\": %.4f, \"pairs_per_particle\": %.3f, "
      "\"rebuilds\": %lld, \"timestep_s\": %.3e, \"measured\": %s}\n",
      r.particles, static_cast<long long>(r.steps), spec.threads, law.c_str(), r.wall_s, r.particle_steps_per_s,
      r.contacts_per_particle, r.pairs_per_particle, static_cast<long long>(r.rebuilds), r.timestep_s,
      spec.measure_every_step ? "true" : "false");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pendular-run: one DEM experiment in-process (periodic cell, paper contact law; wet with --suction)"};
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  pendular-run triaxial --particles 2000 --confining 20kPa --max-strain 0.2 --seed 1 --out run1\n"
      "  pendular-run isotropic --particles 2000 --pressure 10kPa --seed 1 --save sample.xyzr\n"
      "  pendular-run swcc --particles 2000 --pressure 10kPa --theta 20 --suctions 2kPa,5kPa,20kPa,100kPa "
      "--menisci all_admissible --out swcc1\n"
      "  pendular-run bench --packing dense_20000.xyzr --steps 2000 --threads 2 --law peer\n"
      "Exit codes: 0 done, 1 did not converge/complete or runtime error, 2 bad input.");

  Common tri_o;
  std::string confining = "20kPa", out_dir, wetting = "before_loading";
  double max_strain = 0.2, inertial = 1e-3;
  CLI::App* tri = app.add_subcommand("triaxial", "prepare at sigma3 then drained triaxial compression");
  add_common(tri, tri_o);
  tri->add_option("--confining", confining, "sigma3 with unit, e.g. 20kPa (100 Pa to 10 MPa)");
  tri->add_option("--max-strain", max_strain, "final axial strain");
  tri->add_option("--inertial-number", inertial, "sets the axial strain rate");
  tri->add_option("--wetting", wetting,
                  "wet: when menisci form: before_loading (compacted dry as the dry test of this seed, then "
                  "wetted and re-balanced at sigma3) or during_compaction (the sample is compacted wet)")
      ->check(CLI::IsMember({"during_compaction", "before_loading"}))
      ->capture_default_str();
  tri->add_option("--out", out_dir, "directory for result.json and triaxial.csv (the layout of `pendular results`)");
  VtkFlags tri_vtk;
  add_vtk(tri, tri_vtk, "axial strain between VTK loading records (default 0.01); the prepared sample is recorded too");
  std::string sample_cache;
  tri->add_option("--sample-cache", sample_cache,
                  "keep the dry prepared sample in DIR and start from it when a run of the same sample, "
                  "preparation and sigma3 left one there (same results, bit for bit; docs/reproduction.md)")
      ->excludes("--vtk");

  Common iso_o;
  std::string pressure = "10kPa", save;
  CLI::App* iso = app.add_subcommand("isotropic", "loose cloud then isotropic compaction");
  add_common(iso, iso_o);
  iso->add_option("--pressure", pressure, "target mean stress with unit, e.g. 10kPa (100 Pa to 10 MPa)");
  iso->add_option("--save", save, "write the packing (# cell Lx Ly Lz, then x y z r)");
  VtkFlags iso_vtk;
  add_vtk(iso, iso_vtk, "steps between VTK records during compaction (default: only the compacted sample)");

  Common swcc_o;
  std::string swcc_pressure = "10kPa", suctions, swcc_out;
  bool swcc_table = false;
  CLI::App* swcc = app.add_subcommand(
      "swcc", "soil-water characteristic curve: dry compaction to p, then one equilibrium per suction at constant p");
  CLI::Option* swcc_particles = swcc->add_option("--particles", swcc_o.particles, "number of spheres");
  CLI::Option* swcc_seed = swcc->add_option("--seed", swcc_o.seed, "RNG seed of the loose cloud (same seed, same sample)");
  add_packing(swcc, swcc_o, swcc_particles, swcc_seed);
  swcc->add_option("--threads", swcc_o.threads, "OpenMP threads");
  add_preparation(swcc, swcc_o);
  swcc->add_option("--friction", swcc_o.friction_deg, "contact friction angle along the suction path, deg");
  add_law(swcc, swcc_o);
  swcc->add_option("--pressure", swcc_pressure, "constant mean total stress with unit, e.g. 10kPa (100 Pa to 10 MPa)");
  swcc->add_option("--suctions", suctions, "the suction path, in order, with units: e.g. 1kPa,2kPa,5kPa (1 Pa to 100 MPa, "
                                           "at most 64 distinct)")
      ->required();
  swcc->add_option("--theta", swcc_o.theta_deg, "liquid contact angle, deg");
  swcc->add_option("--gamma", swcc_o.gamma, "surface tension with unit (N/m, mN/m), e.g. 0.073N/m (default 0.073 N/m)");
  swcc->add_option("--menisci", swcc_o.menisci,
                   "contacts_only (pseudo-wetting), all_admissible (pseudo-drying) or contacts_then_stretched "
                   "(default, the paper's)")
      ->check(CLI::IsMember({"dry", "contacts_only", "contacts_then_stretched", "all_admissible"}));
  swcc->add_option("--out", swcc_out, "directory for result.json and swcc.csv (the layout of `pendular results`)");
  swcc->add_flag("--table", swcc_table, "print an aligned table with units instead of one JSON object per suction");
  VtkFlags swcc_vtk;
  add_vtk(swcc, swcc_vtk, "steps between VTK records while the servo works (default: the prepared sample and each suction)");

  ex::BenchSpec bs;
  std::string law = "peer";
  CLI::App* bench = app.add_subcommand("bench", "time steps on a packing file");
  bench->add_option("--packing", bs.packing_path, "xyzr packing file")->required()->check(CLI::ExistingFile);
  bench->add_option("--steps", bs.steps, "timed steps")->check(CLI::Range(1, 100000000));
  bench->add_option("--warmup", bs.warmup_steps, "untimed steps first")->check(CLI::Range(0, 100000000));
  bench->add_option("--threads", bs.threads, "OpenMP threads");
  bench->add_option("--law", law,
                    "peer: kn=1450 N/m, viscous damping; paper: kn=2YR1R2/(R1+R2), local damping; hertz: Hertz-Mindlin "
                    "(E = 50 MPa, nu = 0.25), local damping")
      ->check(CLI::IsMember({"peer", "paper", "hertz"}));
  bench->add_option("--rolling-friction", bs.rolling_friction, "rolling resistance mu_r on top of the law (0: none)")
      ->check(CLI::Range(0.0, 1.0));
  bench->add_option("--dt", bs.timestep_s, "time step, s")->check(CLI::Range(1e-12, 1e-3));
  bench->add_option("--skin", bs.skin_m, "Verlet skin, m")->check(CLI::Range(1e-9, 1e-2));
  bench->add_flag("--measure", bs.measure_every_step,
                  "measure every timed step (stresses, stiffness, energies), as the triaxial, isotropic and SWCC "
                  "protocols do; default: unmeasured steps, as the peer decks'");
  bool no_sort = false;
  bench->add_flag("--no-sort", no_sort, "keep the file's particle order (no spatial sorting)");
  bench->add_option("--chunk-particles", bs.particles_per_chunk,
                    "particles per chunk of the step's fixed decomposition (results depend on it, not on --threads)")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();

#ifdef PENDULAR_RUN_JOBS
  JobArgs job_args;
  CLI::App* job = add_job_command(app, job_args);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s (see --help)\n", e.what());
    return 2;
  }
  try {
#ifdef PENDULAR_RUN_JOBS
    if (*job) return run_job_command(job_args);
#endif
    if (*tri) return run_triaxial_cmd(tri_o, confining, max_strain, inertial, wetting, out_dir, tri_vtk, sample_cache);
    if (*iso) return run_isotropic_cmd(iso_o, pressure, save, iso_vtk);
    if (*swcc) return run_swcc_cmd(swcc_o, swcc_pressure, suctions, swcc_out, swcc_table, swcc_vtk);
    bs.sort_particles = !no_sort;
    return run_bench_cmd(bs, law);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
