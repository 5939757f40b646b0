#include "experiments/bench_run.h"

#include <chrono>
#include <stdexcept>

#include "dem/measurements.h"
#include "dem/packing_io.h"

namespace pendular::experiments {

void validate(const BenchSpec& spec) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(!spec.packing_path.empty(), "packing: a file path is required");
  require(spec.steps >= 1 && spec.steps <= 100000000, "steps must be in [1, 1e8]");
  require(spec.warmup_steps >= 0, "warmup_steps must be >= 0");
  require(spec.threads >= 1 && spec.threads <= 256, "threads must be in [1, 256]");
  require(spec.timestep_s > 0 && spec.timestep_s < 1e-3, "dt must be in (0, 1e-3) s");
  require(spec.skin_m > 0 && spec.skin_m < 1e-2, "skin must be in (0, 0.01) m");
  require(spec.rolling_friction >= 0 && spec.rolling_friction <= 1, "rolling_friction must be in [0, 1]");
}

BenchResult run_bench(const BenchSpec& spec, Observer& observer) {
  validate(spec);
  dem::Packing pk = dem::load_packing(spec.packing_path, spec.density_kg_m3);
  dem::SceneSettings set;
  set.law = spec.law;
  set.rolling = spec.rolling_friction > 0 ? dem::RollingModel::sds : dem::RollingModel::none;
  set.params.rolling_friction = spec.rolling_friction;
  set.threads = spec.threads;
  set.particles_per_chunk = spec.particles_per_chunk;
  set.timestep_s = spec.timestep_s;
  set.neighbor.skin_m = spec.skin_m;
  set.neighbor.sort_particles = spec.sort_particles;
  if (spec.law == dem::ContactLaw::peer_linear) {
    set.params.kn_n_per_m = spec.peer_kn_n_per_m;
    set.params.gamma_n_per_s = spec.peer_gamma_n_per_s;
    set.params.gamma_t_per_s = spec.peer_gamma_t_per_s;
    set.local_damping = 0.0;
  }
  dem::Scene scene(std::move(pk.particles), pk.cell, set);
  scene.run(spec.warmup_steps);
  const std::int64_t rebuilds0 = scene.pair_list().rebuild_count;
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t chunk = 500;
  for (std::int64_t done = 0; done < spec.steps;) {
    const std::int64_t k = std::min(chunk, spec.steps - done);
    if (spec.measure_every_step) {
      for (std::int64_t s = 0; s < k; ++s) scene.step(true);
    } else {
      scene.run(k);
    }
    done += k;
    Progress pr;
    pr.phase = "bench";
    pr.step = done;
    pr.fraction = static_cast<double>(done) / static_cast<double>(spec.steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    pr.eta_s = wall * (1.0 - pr.fraction) / pr.fraction;
    observer.on_progress(pr);
    if (observer.cancel_requested()) break;
  }
  BenchResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.particles = scene.particles().size();
  r.steps = scene.steps_done() - spec.warmup_steps;
  r.particle_steps_per_s = static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.wall_s;
  r.rebuilds = scene.pair_list().rebuild_count - rebuilds0;
  scene.step(true);  // untimed measuring step for the contact count
  r.contacts_per_particle = dem::coordination_number(scene);
  r.pairs_per_particle = static_cast<double>(scene.pair_list().pairs.size()) / static_cast<double>(r.particles);
  r.timestep_s = scene.timestep_s();
  return r;
}

}  // namespace pendular::experiments
