// dem_bench [--steps K] [--repeats R] [--threads T] [--kernels automatic|scalar|blocked|all] [--measure] PACKING...
// For each packing, kernel, law (peer deck, paper) and 1 and 2 threads (or only T): best and median
// particle-steps/s over R repeats of K timed steps after the decks' 200 warm-up steps, with contacts
// per particle (the same set-up as pendular-run bench / experiments::run_bench). --kernels picks the
// pair kernel (SceneSettings::pair_kernel; all give the same bits): "all" runs scalar and blocked
// side by side, repeats interleaved. --measure: every timed step measures (stresses, stiffness,
// energies), as the protocols' steps do; without it, unmeasured steps as the peer decks'.
// dem_bench --bandwidth: single-thread STREAM-style triad, DRAM-sized and cache-sized arrays.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dem/measurements.h"
#include "dem/packing_io.h"
#include "dem/scene.h"

namespace dem = pendular::dem;

namespace {

// STREAM-style triad a = b + s c over three arrays of `bytes_per_array`; best of `reps`, in GB/s
// counting 24 bytes per element (two reads, one write; write-allocate traffic not counted).
double triad_gb_per_s(std::size_t bytes_per_array, int reps) {
  const std::size_t n = bytes_per_array / sizeof(double);
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 0.0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double s = 0.5 + r;
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 24.0 * static_cast<double>(n) / dt / 1e9);
  }
  if (a[n / 2] < 0) std::printf("unreachable\n");  // keep the loop
  return best;
}

struct Run {
  double rate = 0, contacts_per_particle = 0;
  long long rebuilds = 0;
};

// As experiments::run_bench: dt 3e-8 s, skin 8.7 um, density 2650; peer law kn = 1450 N/m,
// gamma_n/t = 2e6/1e6 1/s, no local damping; paper law with local damping 0.2.
Run run(const dem::Packing& pk, dem::ContactLaw law, int threads, dem::PairKernel kernel, std::int64_t steps,
        bool measure) {
  dem::SceneSettings set;
  set.law = law;
  set.threads = threads;
  set.timestep_s = 3e-8;
  set.neighbor.skin_m = 8.7e-6;
  set.pair_kernel = kernel;
  if (law == dem::ContactLaw::peer_linear) {
    set.params.kn_n_per_m = 1450.0;
    set.params.gamma_n_per_s = 2e6;
    set.params.gamma_t_per_s = 1e6;
    set.local_damping = 0.0;
  }
  dem::Scene scene(pk.particles, pk.cell, set);
  scene.run(200);
  const long long r0 = scene.pair_list().rebuild_count;
  const auto t0 = std::chrono::steady_clock::now();
  if (measure) {
    for (std::int64_t k = 0; k < steps; ++k) scene.step(true);
  } else {
    scene.run(steps);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Run r;
  r.rate = static_cast<double>(scene.particles().size()) * static_cast<double>(steps) / wall;
  r.rebuilds = scene.pair_list().rebuild_count - r0;
  scene.step(true);
  r.contacts_per_particle = dem::coordination_number(scene);
  return r;
}

const char* name(dem::PairKernel k) {
  return k == dem::PairKernel::scalar ? "scalar" : k == dem::PairKernel::blocked ? "blocked" : "automatic";
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t steps = 2000;
  int repeats = 3;
  std::vector<dem::PairKernel> kernels{dem::PairKernel::automatic};
  std::vector<int> thread_counts{1, 2};
  std::vector<std::string> files;
  bool measure = false;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--steps" && a + 1 < argc) {
      steps = std::atoll(argv[++a]);
    } else if (s == "--repeats" && a + 1 < argc) {
      repeats = std::atoi(argv[++a]);
    } else if (s == "--threads" && a + 1 < argc) {
      thread_counts = {std::max(1, std::atoi(argv[++a]))};
    } else if (s == "--kernels" && a + 1 < argc) {
      const std::string k = argv[++a];
      if (k == "all") {
        kernels = {dem::PairKernel::scalar, dem::PairKernel::blocked};
      } else if (k == "scalar" || k == "blocked" || k == "automatic") {
        kernels = {k == "scalar" ? dem::PairKernel::scalar
                   : k == "blocked" ? dem::PairKernel::blocked
                                    : dem::PairKernel::automatic};
      } else {
        std::fprintf(stderr, "error: --kernels: automatic, scalar, blocked or all\n");
        return 2;
      }
    } else if (s == "--measure") {
      measure = true;
    } else if (s == "--bandwidth") {
      // Memory-traffic ceiling: single-thread triad, DRAM-sized and cache-sized (the 20k working set
      // is a few MB).
      std::printf("triad 256 MB arrays: %.1f GB/s\n", triad_gb_per_s(std::size_t{256} << 20, 5));
      std::printf("triad   2 MB arrays: %.1f GB/s\n", triad_gb_per_s(std::size_t{2} << 20, 200));
      return 0;
    } else if (s == "--help" || s == "-h") {
      std::printf(
          "usage: dem_bench [--steps K] [--repeats R] [--threads T] [--kernels automatic|scalar|blocked|all] [--measure] "
          "PACKING.xyzr...\n"
          "       dem_bench --bandwidth\n");
      return 0;
    } else {
      files.push_back(s);
    }
  }
  if (files.empty() || steps < 1 || repeats < 1) {
    std::fprintf(stderr, "error: give at least one packing file; --steps and --repeats must be >= 1\n");
    return 2;
  }
  std::printf("%s steps, %lld timed after 200 warm-up, best and median of %d\n\n", measure ? "measuring" : "unmeasured",
              static_cast<long long>(steps), repeats);
  std::printf("| particles | kernel | law | threads | best Mps/s | median Mps/s | contacts/particle | rebuilds |\n");
  std::printf("|---:|---|---|---:|---:|---:|---:|---:|\n");
  for (const auto& f : files) {
    const dem::Packing pk = dem::load_packing(f, 2650.0);
    for (auto law : {dem::ContactLaw::peer_linear, dem::ContactLaw::linear}) {
      for (int threads : thread_counts) {
        std::vector<std::vector<double>> rates(kernels.size());
        std::vector<Run> last(kernels.size());
        for (int r = 0; r < repeats; ++r) {
          for (std::size_t k = 0; k < kernels.size(); ++k) {
            last[k] = run(pk, law, threads, kernels[k], steps, measure);
            rates[k].push_back(last[k].rate);
          }
        }
        for (std::size_t k = 0; k < kernels.size(); ++k) {
          std::sort(rates[k].begin(), rates[k].end());
          std::printf("| %zu | %s | %s | %d | %.2f | %.2f | %.4f | %lld |\n", pk.particles.size(), name(kernels[k]),
                      law == dem::ContactLaw::peer_linear ? "peer" : "paper", threads, rates[k].back() / 1e6,
                      rates[k][(rates[k].size() - 1) / 2] / 1e6, last[k].contacts_per_particle, last[k].rebuilds);
        }
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
