// Drained triaxial compression in the periodic cell: axial (z) strain control at a rate chosen from
// a target inertial number, lateral (x, y) total stresses servo-controlled at sigma3.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "experiments/isotropic.h"
#include "experiments/sample_cache.h"

namespace pendular::experiments {

// When a wet test's menisci form.
enum class Wetting {
  during_compaction,  // the sample is compacted wet (the capillary law from the loose cloud on)
  // compacted and stabilised dry, exactly as the dry test of the same seed, then menisci form at
  // its contacts and the servo re-balances the total stress to sigma3 before loading: wet and dry
  // tests of one seed then share their fabric, and their difference is the liquid's alone
  before_loading,
};
// "during_compaction" / "before_loading"; parse: nullopt for any other text.
const char* to_string(Wetting w) noexcept;
std::optional<Wetting> parse_wetting(std::string_view text) noexcept;

struct TriaxialSpec {
  // Sample preparation; its pressure_pa is overridden by confining_pa (compaction to sigma3).
  IsotropicSpec preparation;
  // Wet test if enabled: run_triaxial uses it from the wetting on (Wetting::before_loading:
  // preparation.fluid must be disabled; during_compaction: the whole protocol, preparation.fluid
  // disabled or equal).
  // load_triaxial uses the scene's own law.
  FluidSpec fluid;
  // The default: the paper's "initial state including menisci at contacts only" (Section 4).
  Wetting wetting = Wetting::before_loading;
  double confining_pa = 20e3;        // sigma3
  double max_axial_strain = 0.20;    // engineering, compression positive
  double inertial_number = 1e-3;     // I = rate d50 sqrt(rho / sigma3) picks the axial rate
  double record_strain_interval = 0.001;
  double residual_window = 0.1;      // residual state: last 10 % of the strain range
  int threads = 1;                   // overrides preparation.threads
};

// One row of the time series. Stresses are averages over the steps since the previous record
// (quasi-static path: the average is the meaningful value; instantaneous values carry
// elastic-wave noise).
struct TriaxialRecord {
  std::int64_t step = 0;
  double time_s = 0.0;
  double axial_strain = 0.0;       // 1 - h_zz / h_zz0
  double volumetric_strain = 0.0;  // 1 - V / V0 (contraction positive)
  double sigma_axial_pa = 0.0;
  double sigma_lateral_x_pa = 0.0;
  double sigma_lateral_y_pa = 0.0;
  double p_pa = 0.0;
  double q_pa = 0.0;
  double porosity = 0.0;
  double coordination = 0.0;
  double unbalanced = 0.0;
  // Love–Weber over contact forces only (Eq. 15), averaged like the total stress. In a dry test it
  // equals the total; in a wet one total = contact + capillary (force-based).
  double p_cont_pa = 0.0;
  double q_cont_pa = 0.0;
  // Wet state at the record step itself (all zero when dry): Sr, menisci, Eq. 17 capillary stresses
  // and Eq. 18's split, and the force-based capillary mean stress (see WetSummary).
  double saturation = 0.0;
  std::size_t menisci = 0;
  double p_cap_pa = 0.0, q_cap_pa = 0.0, p_chi_pa = 0.0, p_gamma_pa = 0.0, p_cap_forces_pa = 0.0;
  std::size_t pairs_without_bridge = 0;  // see WetSummary
};

struct TriaxialSummary {
  double peak_q_pa = 0.0;
  double peak_p_pa = 0.0;
  double strain_at_peak = 0.0;
  double phi_peak_deg = 0.0;       // asin((s1 - s3) / (s1 + s3)) at the peak
  double residual_q_pa = 0.0;      // mean over the residual window
  double residual_p_pa = 0.0;
  double phi_residual_deg = 0.0;
  double max_lateral_error = 0.0;  // max |sigma_lat - sigma3| / sigma3 over records (averaged)
  // Failure in contact stresses (paper Section 4.4, Fig. 19): the record of largest q_cont/p_cont.
  double eta_cont_peak = 0.0;
  double p_cont_at_peak_pa = 0.0;
  double q_cont_at_peak_pa = 0.0;
  double strain_at_cont_peak = 0.0;
};

struct TriaxialResult {
  IsotropicResult preparation;      // its scene holds the final (loaded) state
  WetSummary wet_initial;           // at the start of loading (S_r as in the paper's Table 2)
  std::vector<TriaxialRecord> records;
  TriaxialSummary summary;
  double porosity_initial = 0.0;    // at the start of loading
  double axial_strain_rate_per_s = 0.0;
  double inertial_number = 0.0;
  double timestep_s = 0.0;
  std::int64_t stabilisation_steps = 0;
  std::int64_t loading_steps = 0;
  std::int64_t steps = 0;           // all steps, preparation included
  double wall_s = 0.0;              // whole protocol
  double particle_steps_per_s = 0.0;  // over the whole protocol
  double contacts_per_particle = 0.0; // coordination number at the start of loading
  bool cancelled = false;
  bool completed = false;
  // Run with a SampleCache and a shared preparation (experiments/prepared_sample.h): "cached" when
  // it started from the stored sample, "fresh" when it prepared one (and offered it to the cache);
  // empty otherwise. prepared_sample_key is the key (16 hex digits).
  std::string prepared_sample;
  std::string prepared_sample_key;
};

void validate(const TriaxialSpec& spec);
// The preparation run_triaxial runs: spec.preparation at sigma3 with the test's threads, compacted
// wet only for Wetting::during_compaction.
IsotropicSpec preparation_spec(const TriaxialSpec& spec);
// `cache` (optional, must outlive the call): the dry prepared sample (compaction and
// stabilisation) is taken from it when it holds this spec's, and put into it when prepared here.
// A run from the cache has no compaction or stabilisation progress or record points (it reports
// the phase "cached sample" once); its results are bit-identical to a fresh run's, wall time aside.
TriaxialResult run_triaxial(const TriaxialSpec& spec, Observer& observer, SampleCache* cache = nullptr);
// Loading only, on an already prepared scene (at sigma3). Used by run_triaxial and by tests.
TriaxialResult load_triaxial(dem::Scene& scene, const TriaxialSpec& spec, Observer& observer);
TriaxialSummary summarise(const std::vector<TriaxialRecord>& records, double confining_pa, double residual_window);

}  // namespace pendular::experiments
