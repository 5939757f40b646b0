// A DEM scene: spheres in a periodic cell, a pairwise law (dem/law/), Cundall local damping and a
// leapfrog integrator. The law and the SIMD lanes are chosen once, at construction (the scene's
// KernelTable), never per contact.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "dem/halo.h"
#include "dem/kernel_io.h"
#include "dem/kernel_table.h"
#include "dem/law/law_params.h"
#include "dem/pair_list.h"
#include "dem/particles.h"
#include "dem/periodic_cell.h"
#include "dem/simd.h"
#include "dem/stress.h"
#include "capillary/capillary_params.h"

namespace pendular::dem {

// Every sum of a step (a particle's force and torque, the stresses and energies of a measuring
// step, the unbalanced force) is taken in an order fixed by the pair list alone: the rows are cut
// into chunk_count(n, SceneSettings::particles_per_chunk) chunks of about equal pair count; a
// chunk's rows add to its own particles in row order, and their contributions to particles of later chunks are added after every chunk's
// own, in chunk order, then row order. Threads take whole chunks, so a step gives the same bits on
// any number of threads (and on every SIMD width: Scene tests). Threads beyond the chunk count
// add no speed to the pair phase.
inline constexpr std::size_t kParticlesPerChunk = 8192;
inline constexpr std::size_t kMaxChunks = 64;
std::size_t chunk_count(std::size_t particles, std::size_t particles_per_chunk = kParticlesPerChunk);

struct SceneSettings {
  ContactLaw law = ContactLaw::linear;
  RollingModel rolling = RollingModel::none;
  LawParams params;
  double local_damping = 0.2;   // Cundall non-viscous damping coefficient
  double timestep_s = 0.0;      // 0: timestep_safety times the critical step
  double timestep_safety = 0.5;
  NeighborSettings neighbor;    // skin_m 0: the scene uses 0.4 times the smallest radius
  int threads = 1;
  PairKernel pair_kernel = PairKernel::automatic;
  // The SIMD lanes of the blocked kernels and the integration (every choice gives the same bits;
  // tests run each). automatic: the widest the CPU has. A set the CPU lacks is refused at
  // construction (std::invalid_argument naming it).
  Simd simd = Simd::automatic;
  // The step's fixed decomposition (chunk_count above): a property of the scene, like its law, so
  // results depend on it and not on `threads`. Tests lower it to cut small scenes into chunks.
  std::size_t particles_per_chunk = kParticlesPerChunk;
  // Capillary bridges (core/capillary): nullopt or mode dry = a dry scene (the dry kernel,
  // unchanged). Otherwise validated at construction (capillary::validate, capillary::check_radii on
  // the radii); the neighbour range_factor is raised to capillary::interaction_range_factor. The
  // scene shares the table. Read at construction / set_capillary only.
  std::optional<capillary::CapillaryParams> capillary;
};

struct SceneState;  // dem/scene_state.h

// What a step measures (last_measure()). normal_stresses: every scalar and the affine stiffness,
// and of the stress moments their diagonal only, which is all that a servo on the cell's axes and
// the p, q records read; the off-diagonal moments are NaN, so a reader that needs them fails
// loudly. It saves the blocked kernel 6 of the 9 moment sums per pair (12 of 18 wet); the diagonal
// is the same bits as a full measurement's, and the trajectory does not depend on the choice.
enum class Measure : std::uint8_t { none, normal_stresses, full };

// Quantities gathered during a measuring step (configuration at the start of that step).
struct StepMeasure {
  StressAccumulator stress;                // per force type, N m
  Eigen::Vector3d affine_stiffness_n_m = Eigen::Vector3d::Zero();  // sum kn n_k^2 l_k^2 (servo gain)
  std::int64_t contacts = 0;               // pairs with overlap > 0
  double contact_force_sum_n = 0.0;        // sum of |f| over contacts
  double elastic_energy_j = 0.0;           // normal + tangential (+ rolling) spring energy
  double net_force_sum_n = 0.0;            // sum over particles of |F| (before damping)
  std::int64_t menisci = 0;                // pairs holding a capillary bridge (wet scenes)
};

class Scene {
 public:
  Scene(Particles particles, PeriodicCell cell, SceneSettings settings);
  // A scene that continues from a state another scene had (Scene::state(), or one deserialized by
  // dem/scene_io.h): the same steps follow, bit for bit, whatever state.settings.threads and simd
  // say. No list rebuild happens here. A wet state needs its table in state.settings.capillary.
  // Throws std::invalid_argument naming what is wrong (check_scene_state, the capillary block as at
  // construction, lanes the CPU lacks).
  explicit Scene(SceneState state);
  // The whole state the continuation depends on, copied (dem/scene_state.h).
  SceneState state() const;

  // One step; unless Measure::none, fills last_measure() for the configuration the forces saw.
  // Wet scenes: a pair whose (r, u*) the bridge table does not cover throws std::runtime_error
  // with capillary::pair_domain_error (naming the particle ids) before the integration: positions,
  // velocities and time are not advanced (forces and pair states are partly updated).
  void step(Measure measure);
  void step(bool measure = false) { step(measure ? Measure::full : Measure::none); }
  void run(std::int64_t steps);

  // The mutable view marks the kernel's kinematics copy and the pair list's law constants stale
  // (both are rebuilt at the next step, so a changed radius or mass reaches every kernel alike):
  // change particles through a fresh call, not through a reference kept across steps.
  Particles& particles() {
    kin_valid_ = false;
    pair_constants_for_ = {};
    masses_stale_ = true;
    return particles_;
  }
  const Particles& particles() const { return particles_; }
  PeriodicCell& cell() { return cell_; }
  const PeriodicCell& cell() const { return cell_; }
  const PairList& pair_list() const { return pairs_; }
  SceneSettings& settings() { return settings_; }
  const SceneSettings& settings() const { return settings_; }
  const StepMeasure& last_measure() const { return measure_; }
  // The lanes this scene's kernels use (settings().simd resolved at construction).
  Simd simd() const { return simd_; }

  double timestep_s() const { return dt_; }
  // Leapfrog stability estimate, min over particles of the normal model's step: linear laws
  // sqrt(3 m / (4 pi kn(r, r))), Yade's P-wave step r sqrt(rho / Y) for the paper's law; Hertz, the
  // Rayleigh-wave step pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
  double critical_timestep_s() const;
  void set_timestep_s(double dt_s) { dt_ = dt_s; }
  double time_s() const { return time_; }
  std::int64_t steps_done() const { return steps_; }

  // Switches the capillary law (nullopt or mode dry: dry). Validates as at construction (throws
  // std::invalid_argument naming the field, or the first uncovered pair of radii), raises the
  // neighbour range_factor as needed (never lowers it) and rebuilds the list. Menisci persist.
  void set_capillary(std::optional<capillary::CapillaryParams> params);
  // The active capillary law, or nullptr for a dry scene.
  const capillary::CapillaryParams* capillary() const { return capillary_ ? &*capillary_ : nullptr; }

  // Drops the wet kernel's per-pair lookup caches (PairList::bridge): the next step looks every
  // meniscus up again. Results are unchanged bit for bit (what the caches' test checks).
  void forget_lookup_caches();
  // Forces an immediate neighbour rebuild (after external changes to positions or radii).
  void rebuild_neighbors();
  // Index of the particle with the given id (ids survive spatial sorting); linear search.
  std::size_t index_of(std::uint32_t id) const;

 private:
  void apply_capillary(std::optional<capillary::CapillaryParams> params);
  // Fills the pair list's per-pair law constants (PairList::reduced_radius, ::rolling_damping)
  // when the list, the law, its parameters or the particles changed since they were filled, and
  // ::reduced_mass, when the list holds it, after a change to the particles.
  void refresh_pair_constants();

  Particles particles_;
  PeriodicCell cell_;
  SceneSettings settings_;
  PairList pairs_;
  // What PairList's law constants were filled for (refresh_pair_constants).
  struct PairConstantsKey {
    std::int64_t build = -1;
    ContactLaw law = ContactLaw::linear;
    RollingModel rolling = RollingModel::none;
    LawParams params;
    bool operator==(const PairConstantsKey&) const = default;
  } pair_constants_for_;
  // A particle may have changed (particles()) since the list build filled PairList::reduced_mass:
  // refresh_pair_constants refills it then, and only then (a build has just computed it).
  bool masses_stale_ = false;
  StepMeasure measure_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  Simd simd_ = Simd::sse2;
  const detail::KernelTable* kernels_ = nullptr;  // of simd_
  std::optional<capillary::CapillaryParams> capillary_;  // validated, mode != dry; nullopt: dry kernel
  // The step's fixed decomposition (see kParticlesPerChunk): chunks of whole rows, by pair count,
  // and their halo slots (detail::HaloView), fixed by the pair list alone, never by the thread
  // count. Recomputed at each list build.
  struct Chunks {
    std::vector<std::size_t> bounds;       // chunk c holds rows and particles [bounds[c], bounds[c+1])
    std::vector<std::uint32_t> slot_of;    // parallel to the pairs: halo slot or detail::kNoSlot
    std::vector<std::uint32_t> slot_base;  // chunk c's slots are [slot_base[c], slot_base[c+1])
    std::vector<std::uint32_t> halo_targets;  // particles with slots, ascending
    std::vector<std::uint32_t> halo_first, halo_list;  // per target, its slots ascending
    std::vector<double> slots;             // detail::kSlotDoubles per slot
    std::int64_t build = -1;               // PairList::rebuild_count they were made for
    // Per chunk, the runs [first, second) of its particles with a slot from a chunk of another
    // thread: the fused integration leaves them for after the barrier. For `threads` threads.
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> deferred;
    int deferred_threads = 0;
    std::int64_t deferred_build = -1;
  };
  Chunks chunks_;
  void make_chunks();
  void make_deferred(int threads);
  // The step's parts (scene.cpp): inputs, the per-thread pair phase, the reduction.
  struct StepWork;
  detail::ForceInputs force_inputs();
  detail::StepConsts step_consts() const;
  void pair_phase(StepWork& w, int thread, int threads);
  double reduce(const StepWork& w);  // throws for an out-of-table pair; returns the max displacement^2
  // The blocked kernel's copy of positions, velocities, radii and 1/m (detail::kKinStride doubles
  // per particle from a 32-byte boundary): refilled after a rebuild or a mutable particles() call,
  // kept current by the integration otherwise.
  std::vector<double> kin_storage_;
  double* kin_ = nullptr;
  bool kin_valid_ = false;
  void refresh_kin();
};

}  // namespace pendular::dem
