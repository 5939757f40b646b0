// The one validator of experiment settings: every domain of a protocol's inputs is written here
// (or in the core function that owns it, which this calls), once. The daemon's submit path, its
// workers and pendular-run all ask these functions, so a spec that passes them runs.
//
// Errors are structured: the field, the allowed range and the given value. Fields are named by a
// path in core's settings, one section per concept:
//   sample.{particles, psd_curve, psd_curve[i].diameter_m, psd_curve[i].mass_fraction_passing,
//           cloud_solid_fraction}
//   material.{young_pa, stiffness_ratio, friction_deg, density_kg_m3, local_damping, timestep_safety}
//   preparation.{pressure_pa, preset, compaction_friction_deg, stress_tolerance, unbalanced_threshold,
//                max_inertial_number, max_steps, check_interval}
//   fluid.{suction_pa, contact_angle_deg, surface_tension_n_per_m, menisci, table_accuracy},
//   preparation.fluid (a triaxial's preparation fluid, as a whole)
//   triaxial.{confining_pa, max_axial_strain, inertial_number, record_strain_interval,
//             residual_window, wetting}
//   swcc.{suctions_pa, suctions_pa[i], pressure_pa}
//   outputs.{vtk_dir, vtk_every_strain, vtk_every_steps}
//   threads
// An adapter renames them for its users (renamed(): the service's JSON paths, pendular-run's flags).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/isotropic.h"
#include "experiments/material.h"
#include "experiments/swcc.h"
#include "experiments/triaxial.h"
#include "experiments/vtk_recorder.h"

namespace pendular::experiments {

struct FieldError {
  std::string field;    // e.g. "triaxial.max_axial_strain"
  std::string range;    // what is allowed, with unit: "(0, 0.5]", "[0, 85] deg", "{dry, contacts_only}"
  std::string got;      // the value given, as text
  std::string why;      // optional: the rule behind a range that depends on other fields
  std::string message;  // one line: "<field> must be in <range>, got <got>[ (<why>)]"
};

// The same error under another name of its field (message rebuilt).
FieldError renamed(FieldError e, std::string field);

// Each returns the first failing field (in the order of the section list above), or nullopt.
// Fields of one settings struct only:
std::optional<FieldError> check(const SampleSpec& s);
std::optional<FieldError> check(const MaterialSpec& m);
// The fluid's own fields (nothing if disabled, except that a disabled fluid takes no suction).
std::optional<FieldError> check(const FluidSpec& f);
// Whole protocols, cross-field rules included: the preparation, and for an enabled fluid the
// scene's bridge table over the size distribution's radii (tables::validate: contact angle,
// surface tension, radius ratio, u* of the largest sphere at every suction), and that the
// periodic cell stays wider than the neighbour list's reach (enough particles for the grading).
std::optional<FieldError> check(const IsotropicSpec& s);
std::optional<FieldError> check(const TriaxialSpec& s);
std::optional<FieldError> check(const SwccSpec& s);
// VTK output settings (experiments/vtk_recorder.h).
std::optional<FieldError> check(const VtkOutput& v);

// Text inputs of an adapter: a meniscus mode name ("fluid.menisci") and a wetting name
// ("triaxial.wetting"); the range lists the accepted names.
std::optional<FieldError> check_meniscus_mode_name(std::string_view name);
// The protocols' contact laws: linear (the paper's) and hertz_mindlin (peer_linear is the benchmark's).
std::optional<FieldError> check_contact_law_name(std::string_view name);
std::optional<FieldError> check_wetting_name(std::string_view name);
// A preparation preset name ("preparation.preset": paper, dense, loose, custom).
std::optional<FieldError> check_preparation_name(std::string_view name);

// Throws std::invalid_argument(e.message): what the run_* functions do on a bad spec.
[[noreturn]] void throw_field_error(const FieldError& e);

// Everything a worker constructs before its first step, without stepping: the loose cloud, the
// scene with its contact law and neighbour list, and for a wet protocol the bridge table spec over
// the cloud's radii (validated, not built). Throws what the protocol would throw (check() first).
// A test hook: a spec that passes check() must pass this.
struct DryRun {
  std::size_t particles = 0;
  double rmin_m = 0, rmax_m = 0;    // of the cloud
  double timestep_s = 0;
  std::size_t pairs = 0;            // in the neighbour list at the start
  std::optional<tables::TableSpec> table;  // the wet protocol's table (a triaxial's or path's)
};
DryRun dry_run(const IsotropicSpec& s);
DryRun dry_run(const TriaxialSpec& s);
DryRun dry_run(const SwccSpec& s);

}  // namespace pendular::experiments
