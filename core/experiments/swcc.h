// Soil–water characteristic curve (paper Section 3.2, Fig. 9) and the capillary stresses along a
// hydraulic path (Section 4.2, Fig. 16, Eq. 18): an isotropic sample held at a constant mean TOTAL
// stress p while the suction follows a list of values.
//
// Protocol:
//  1. Preparation: the dry loose cloud is compacted to p (run_isotropic, fluid off), so every
//     contact angle, meniscus mode and path of one seed starts from the same packing and differs
//     only by the liquid.
//     The contact friction is then set to preparation.material.friction_deg for the path.
//  2. One scene bridge table covering all the path's suctions (theta, the sample's radii, gamma)
//     is built (or taken from fluid.table_provider, e.g. a daemon's cache).
//  3. For each suction in the given order: the capillary law is set at that suction (the menisci
//     mode decides which pairs hold bridges: contacts_only = the paper's pseudo-wetting path,
//     all_admissible = its pseudo-drying path), the servo re-balances the total stress to p, and
//     one record is taken at rest.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "experiments/isotropic.h"

namespace pendular::experiments {

struct SwccSpec {
  // Sample, material, compaction friction, tolerances, step limits. Its pressure_pa and threads
  // are overridden by the fields below; its fluid must be disabled (the preparation is dry).
  IsotropicSpec preparation;
  // The liquid: enabled, contact_angle_deg, surface_tension_n_per_m, menisci (not dry),
  // table_provider. fluid.suction_pa is not used: the path's suctions replace it.
  FluidSpec fluid;
  std::vector<double> suctions_pa;  // the path, in order; 1 to 64 distinct values, each in (0, 1e8] Pa
  double pressure_pa = 10e3;        // constant mean total stress p
  int threads = 1;
};

// One point of the path, taken at rest after the servo converged at that suction.
struct SwccRecord {
  double suction_pa = 0;
  double saturation = 0;                    // S_r, fraction of the void volume
  std::size_t menisci = 0;
  std::size_t pairs_without_bridge = 0;     // no admissible bridge there (see WetSummary)
  double porosity = 0;
  double coordination = 0;                  // 2 contacts / particles
  double p_pa = 0;                          // mean total stress
  double q_pa = 0;                          // total deviator, s_zz - (s_xx + s_yy) / 2
  double p_cap_pa = 0, q_cap_pa = 0;        // Eq. 17 (compression positive: tensile < 0)
  double p_chi_pa = 0, p_gamma_pa = 0;      // Eq. 18, p_chi + p_gamma = p_cap
  double p_cap_forces_pa = 0;               // Love–Weber over the capillary forces
  double overlapping_menisci_fraction = 0;  // pendular-regime check (0 = every bridge separate)
  double unbalanced = 0;
  std::int64_t steps = 0;                   // servo steps at this suction (plus the record step)
  bool converged = false;                   // the servo met the stress tolerance before max_steps
};

struct SwccResult {
  IsotropicResult preparation;  // its scene holds the final state; bridge_table is the path's table
  std::vector<SwccRecord> records;  // one per suction reached, in path order
  std::int64_t steps = 0;           // all steps, preparation included
  double wall_s = 0;
  bool cancelled = false;
  bool completed = false;           // every suction of the path recorded
  bool converged = false;           // completed, and the preparation and every record converged
};

// Throws std::invalid_argument naming the field and its range.
void validate(const SwccSpec& spec);
// Runs the protocol. Observer: phases "compaction", then "suction <i>/<n>"; Progress::fraction is
// the fraction of the whole path (the preparation counts as one path point). Cancellation stops at
// the next check; the records taken so far are kept. Throws std::invalid_argument on a bad spec,
// std::runtime_error if the table cannot be built or a pair leaves it.
SwccResult run_swcc(const SwccSpec& spec, Observer& observer);

}  // namespace pendular::experiments
