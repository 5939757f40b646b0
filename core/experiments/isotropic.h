// Sample preparation: a random loose cloud, then isotropic compaction by a stress servo to a
// target mean stress. Friction during compaction is separate from the loading friction: low
// friction gives dense samples, the loading value gives looser ones. Named presets fix it
// (experiments/preparation.h); the default is the paper's calibrated sample.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "dem/scene.h"
#include "experiments/material.h"
#include "experiments/observer.h"
#include "experiments/preparation.h"

namespace pendular::experiments {

struct IsotropicSpec {
  SampleSpec sample;
  MaterialSpec material;
  FluidSpec fluid;                     // wet compaction if enabled (table built from the cloud's radii)
  double pressure_pa = 10e3;           // target mean total stress
  // The preset that fixes the compaction friction (experiments/preparation.h). custom: the
  // friction is compaction_friction_deg, which a named preset leaves unset (or sets to its own value).
  Preparation preset = kDefaultPreparation;
  std::optional<double> compaction_friction_deg;  // deg, custom only
  double stress_tolerance = 0.01;      // |p - target| / target, and each axis within 2x this
  double unbalanced_threshold = 0.01;  // unbalanced-force ratio to accept equilibrium
  // Compaction strain-rate cap from an inertial number I = rate d50 sqrt(rho / p).
  double max_inertial_number = 2e-2;
  std::int64_t max_steps = 2000000;
  std::int64_t check_interval = 100;   // steps between convergence checks / progress reports
  int threads = 1;
};

// The wet state at a record point (all zero in a dry scene): menisci, S_r, the share of particles
// with overlapping wetted caps (the pendular-regime check), and the capillary stresses, Eq. 17
// (p_cap, q_cap; p_chi + p_gamma = p_cap, Eq. 18) beside Love–Weber over capillary forces.
// Stresses compression positive, Pa.
struct WetSummary {
  bool wet = false;
  std::size_t menisci = 0;
  // Pairs that get no meniscus because no admissible bridge exists there (wet::WetSceneState:
  // delta1 would exceed 90 deg - theta; small u*, large radius ratio). Physics, reported.
  std::size_t pairs_without_bridge = 0;
  double saturation = 0;
  double overlapping_menisci_fraction = 0;
  double p_cap_pa = 0, q_cap_pa = 0, p_chi_pa = 0, p_gamma_pa = 0;
  double p_cap_forces_pa = 0;
};
// The wet summary of a scene now (zero for a dry scene). Throws std::runtime_error naming the pair
// if a meniscus lies outside the scene's table.
WetSummary wet_summary(const dem::Scene& scene);
// Copies the per-record wet fields of `w` into a record (TriaxialRecord, SwccRecord).
template <class Record>
void assign_wet(Record& r, const WetSummary& w) {
  r.saturation = w.saturation;
  r.menisci = w.menisci;
  r.pairs_without_bridge = w.pairs_without_bridge;
  r.p_cap_pa = w.p_cap_pa;
  r.q_cap_pa = w.q_cap_pa;
  r.p_chi_pa = w.p_chi_pa;
  r.p_gamma_pa = w.p_gamma_pa;
  r.p_cap_forces_pa = w.p_cap_forces_pa;
}

struct IsotropicResult {
  std::unique_ptr<dem::Scene> scene;   // the prepared state, ready for loading
  WetSummary wet;                      // at the end of compaction
  bool converged = false;
  bool cancelled = false;
  double porosity = 0.0;
  double p_pa = 0.0;
  Eigen::Matrix3d stress_pa = Eigen::Matrix3d::Zero();
  double coordination = 0.0;
  double unbalanced = 0.0;
  double timestep_s = 0.0;
  double critical_timestep_s = 0.0;
  std::int64_t steps = 0;
  double wall_s = 0.0;
  // Wet runs: the scene's bridge table (the scene points into it: keep it while the scene lives).
  std::shared_ptr<const tables::BridgeTable> bridge_table;
};

// The contact friction of the compaction, deg: the preset's, or the custom value (0 if a custom
// spec lacks it, which check() refuses).
double effective_compaction_friction_deg(const IsotropicSpec& spec) noexcept;
// The contact friction the prepared scene is built with, deg: the compaction friction, or for a
// packing taken as prepared (no compaction, so no preset applies) the loading friction, so that it
// is loaded as it is, without a re-balance.
double preparation_friction_deg(const IsotropicSpec& spec) noexcept;

// Throws std::invalid_argument (field and range in the message) on a bad spec.
void validate(const IsotropicSpec& spec);
IsotropicResult run_isotropic(const IsotropicSpec& spec, Observer& observer);

// Servo an existing scene to an isotropic stress (used after a friction change); returns steps.
struct HoldResult {
  std::int64_t steps = 0;
  bool converged = false;
  bool cancelled = false;
};
// The servo's strain-rate cap of a preparation, 1/s: its max_inertial_number at its pressure_pa,
// I = rate d50 sqrt(rho / p).
double compaction_max_rate_per_s(const IsotropicSpec& spec);
HoldResult hold_isotropic(dem::Scene& scene, double pressure_pa, double max_rate_per_s, double tolerance,
                          double unbalanced_threshold, std::int64_t max_steps, std::int64_t check_interval,
                          std::string_view phase, Observer& observer);

}  // namespace pendular::experiments
