// dem_bench [--steps K] [--repeats R] PACKING...
// For each packing, 1 and 2 threads, peer-deck law and paper law: best and median particle-steps/s
// over R repeats of K timed steps (after the decks' 200 warm-up steps), with contacts per particle.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <chrono>

#include "experiments/bench_run.h"

namespace ex = pendular::experiments;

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

}  // namespace

int main(int argc, char** argv) {
  std::int64_t steps = 2000;
  int repeats = 3;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--steps" && a + 1 < argc) {
      steps = std::atoll(argv[++a]);
    } else if (s == "--repeats" && a + 1 < argc) {
      repeats = std::atoi(argv[++a]);
    } else if (s == "--bandwidth") {
      // Memory-traffic ceiling: single-thread triad, DRAM-sized and cache-sized (the 20k working set
      // is a few MB).
      std::printf("triad 256 MB arrays: %.1f GB/s\n", triad_gb_per_s(std::size_t{256} << 20, 5));
      std::printf("triad   2 MB arrays: %.1f GB/s\n", triad_gb_per_s(std::size_t{2} << 20, 200));
      return 0;
    } else if (s == "--help" || s == "-h") {
      std::printf("usage: dem_bench [--steps K] [--repeats R] PACKING.xyzr...\n       dem_bench --bandwidth\n");
      return 0;
    } else {
      files.push_back(s);
    }
  }
  if (files.empty() || steps < 1 || repeats < 1) {
    std::fprintf(stderr, "error: give at least one packing file; --steps and --repeats must be >= 1\n");
    return 2;
  }
  std::printf("| particles | law | threads | best Mps/s | median Mps/s | contacts/particle | rebuilds |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|\n");
  ex::NullObserver obs;
  for (const auto& f : files) {
    for (auto law : {pendular::dem::LawKind::kPeer, pendular::dem::LawKind::kPaper}) {
      for (int threads : {1, 2}) {
        std::vector<double> rates;
        ex::BenchResult last;
        for (int r = 0; r < repeats; ++r) {
          ex::BenchSpec spec;
          spec.packing_path = f;
          spec.steps = steps;
          spec.threads = threads;
          spec.law = law;
          last = ex::run_bench(spec, obs);
          rates.push_back(last.particle_steps_per_s);
        }
        std::sort(rates.begin(), rates.end());
        std::printf("| %zu | %s | %d | %.2f | %.2f | %.2f | %lld |\n", last.particles,
                    law == pendular::dem::LawKind::kPeer ? "peer" : "paper", threads, rates.back() / 1e6,
                    rates[rates.size() / 2] / 1e6, last.contacts_per_particle, static_cast<long long>(last.rebuilds));
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
