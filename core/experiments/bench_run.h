// Timed steps on a given packing: the engine's throughput, comparable with the peer codes' decks.
#pragma once

#include <cstdint>
#include <string>

#include "dem/scene.h"
#include "experiments/observer.h"

namespace pendular::experiments {

struct BenchSpec {
  std::string packing_path;
  std::int64_t steps = 2000;
  std::int64_t warmup_steps = 200;  // as the decks' first `run 200`
  int threads = 1;
  dem::ContactLaw law = dem::ContactLaw::peer_linear;
  // Peer-deck law: constant kn, kt = 0.5 kn, mu = tan 30, gamma_n/t = 2e6/1e6 1/s, dt = 3e-8 s.
  double peer_kn_n_per_m = 1450.0;
  double peer_gamma_n_per_s = 2e6;
  double peer_gamma_t_per_s = 1e6;
  double timestep_s = 3e-8;          // used for both laws so the work per step is comparable
  double skin_m = 8.7e-6;
  double density_kg_m3 = 2650.0;
  bool sort_particles = true;
  // The step's fixed decomposition (dem::SceneSettings::particles_per_chunk), a benchmark knob.
  std::size_t particles_per_chunk = dem::kParticlesPerChunk;
  // Rolling resistance (dem/law/rolling.h) on top of the law; 0: none.
  double rolling_friction = 0.0;
  // Measure every timed step (stresses, stiffness, energies), as the protocols' steps do; false:
  // unmeasured steps, as the peer decks' (no output between their thermo lines).
  bool measure_every_step = false;
};

struct BenchResult {
  std::size_t particles = 0;
  std::int64_t steps = 0;
  double wall_s = 0.0;                // timed loop only
  double particle_steps_per_s = 0.0;
  double contacts_per_particle = 0.0; // 2 contacts / N (coordination) at the end
  double pairs_per_particle = 0.0;    // Verlet pairs / N
  std::int64_t rebuilds = 0;          // during the timed loop
  double timestep_s = 0.0;
};

void validate(const BenchSpec& spec);
BenchResult run_bench(const BenchSpec& spec, Observer& observer);

}  // namespace pendular::experiments
