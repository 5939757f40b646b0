// dem_bench [--steps K] [--repeats R] PACKING...
// For each packing, 1 and 2 threads, peer-deck law and paper law: best and median particle-steps/s
// over R repeats of K timed steps (after the decks' 200 warm-up steps), with contacts per particle.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "experiments/bench_run.h"

namespace ex = pendular::experiments;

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
    } else if (s == "--help" || s == "-h") {
      std::printf("usage: dem_bench [--steps K] [--repeats R] PACKING.xyzr...\n");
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
